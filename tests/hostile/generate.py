"""Generates the hostile-input corpus: variants of the example vehicle and mission files that a
careless user or an attacker could hand to the loaders (recursive and exponential aliases, deep
nesting, duplicate keys, bytes that are not UTF-8, numbers beyond any physical value, wrong types,
tags, syntax errors, special files), next to the small hand-written files in tests/hostile/files/.

Used by tests/python/test_hostile_corpus.py at test time; also a script, to write the corpus out
(for instance as fuzzing seeds):

    python tests/hostile/generate.py OUT_DIR
"""

from __future__ import annotations

import dataclasses
import re
import shutil
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
HAND_WRITTEN = Path(__file__).resolve().parent / "files"

# Values put in place of a number; each must be refused or loaded, never crash or hang.
BAD_NUMBERS = ["1e308", "-1e308", ".nan", ".inf", "-.inf", "1.0e+30", "-5", "0", "x", "[]", "{}",
               "!!binary aGk=", "*undefined", "&a", "~", "0x10", "1_000", "'3'", "1e-320"]
# At most this many numbers of each base file get each bad value (evenly spread over the file).
NUMBER_SITES = 6


@dataclasses.dataclass
class Case:
    name: str   # file name in the corpus folder
    kind: str   # "vehicle" or "mission"
    data: bytes


def laughs(levels: int, fan: int) -> str:
    text = 'l0: &l0 ["lol"]\n'
    for i in range(1, levels):
        text += f"l{i}: &l{i} [" + ", ".join([f"*l{i - 1}"] * fan) + "]\n"
    return text


def _appended(text: str) -> dict[str, str]:
    """Whole-document mutations of a base text, by name."""
    lines = text.splitlines(keepends=True)
    first_key = next(line for line in lines if re.match(r"^[a-z_]+:", line))
    return {
        "recursive_alias": text + "zz: &r [1, *r]\n",
        "recursive_map_alias": text + "zz: &m {a: *m}\n",
        "billion_laughs": text + laughs(10, 10),
        "laughs_in_block": text.replace("\nname:", "\n" + laughs(9, 10) + "name:", 1),
        "deep_flow_200": text + "zz: " + "[" * 200 + "]" * 200 + "\n",
        "deep_flow_5000": text + "zz: " + "[" * 5000 + "]" * 5000 + "\n",
        "deep_block_100": text + "".join("  " * i + f"k{i}:\n" for i in range(100)) + "  " * 100 + "v: 1\n",
        "duplicate_top_key": text + first_key,
        "duplicate_block": text + "".join(lines[lines.index(first_key):lines.index(first_key) + 1]),
        "tab_indent": text.replace("\n  ", "\n\t", 3),
        "syntax_error": text + "zz: [1, 2\n",
        "unclosed_quote": text + 'zz: "abc\n',
        "bad_tag": text + "zz: !!python/object:os.system ls\n",
        "custom_tag": text.replace(": ", ": !custom ", 1),
        "undefined_alias": text + "zz: *nowhere\n",
        "top_level_list": "- " + text.replace("\n", "\n  "),
        "top_level_scalar": "just text\n",
        "empty": "",
        "only_comment": "# nothing\n",
        "null_document": "~\n",
        "truncated_half": text[: len(text) // 2],
        "unknown_key": text + "colour: red\n",
        "huge_scalar": text + "zz: " + "a" * 200_000 + "\n",
        "many_keys": text + "".join(f"k{i}: {i}\n" for i in range(3000)),
        "multi_document": text + "---\n" + text,
        "complex_key": text + "? [a, b]\n: 1\n",
        "control_char": text.replace("\n", "\n\x01", 1),
        "bom_utf8": "\ufeff" + text,
    }


def _byte_cases(data: bytes) -> dict[str, bytes]:
    lines = data.split(b"\n")
    mid = len(lines) // 2
    return {
        "latin1_byte": b"\n".join(lines[:mid] + [lines[mid] + b" # caf\xe9"] + lines[mid + 1:]),
        "invalid_utf8_value": data.replace(b"name: ", b"name: \xff\xfe", 1),
        "description_not_utf8": data.replace(b"\nname:", b"\ndescription: \xc3\x28\nname:", 1),
        "nul_byte": data.replace(b"\n", b"\n\x00", 1),
        "utf16": data.decode("utf-8").encode("utf-16"),
        "overlong_utf8": data + b"zz: \xc0\xaf\n",
        "surrogate_utf8": data + b"zz: \xed\xa0\x80\n",
    }


_NUMBER = re.compile(r"(?<=[\s\[,:])-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?(?=[\s,\]\}])")


def _number_cases(text: str) -> dict[str, str]:
    sites = [m for m in _NUMBER.finditer(text)]
    if not sites:
        return {}
    step = max(1, len(sites) // NUMBER_SITES)
    chosen = sites[::step][:NUMBER_SITES]
    out = {}
    for k, site in enumerate(chosen):
        for j, bad in enumerate(BAD_NUMBERS):
            out[f"number{k}_{j}"] = text[:site.start()] + bad + text[site.end():]
    return out


def _mission_cases(text: str) -> dict[str, str]:
    out = {
        "priority_huge": re.sub(r"priority: \d+", "priority: 1.0e+30", text, count=1),
        "priority_negative_huge": re.sub(r"priority: \d+", "priority: -3000000000", text, count=1),
        "vehicle_passwd": re.sub(r"^vehicle: .*$", "vehicle: /etc/passwd", text, count=1, flags=re.M),
        "vehicle_dev_zero": re.sub(r"^vehicle: .*$", "vehicle: /dev/zero", text, count=1, flags=re.M),
        "vehicle_dev_random": re.sub(r"^vehicle: .*$", "vehicle: /dev/random", text, count=1, flags=re.M),
        "vehicle_folder": re.sub(r"^vehicle: .*$", "vehicle: /tmp", text, count=1, flags=re.M),
        "vehicle_missing": re.sub(r"^vehicle: .*$", "vehicle: nowhere.yaml", text, count=1, flags=re.M),
        "vehicle_recursive": re.sub(r"^vehicle: .*$", "vehicle: vehicle_recursive_alias.yaml", text, count=1, flags=re.M),
    }
    sim = "\nsimulation:\n"
    if sim in text:
        out["end_state_nowhere"] = text.replace(sim, sim + "  end_state: nowhere\n", 1) \
            if "end_state:" not in text else re.sub(r"end_state: \S+", "end_state: nowhere", text)
        out["end_after_negative"] = re.sub(r"end_after_s: \S+", "end_after_s: -5", text) \
            if "end_after_s:" in text else text.replace(sim, sim + "  end_after_s: -5\n", 1)
    return out


def _vehicle_cases(text: str) -> dict[str, str]:
    return {
        "mass_twice": text.replace("  mass_kg:", "  mass_kg: 3\n  mass_kg:", 1),
        "mass_1e308": re.sub(r"mass_kg: \S+", "mass_kg: 1e308", text, count=1),
        "preset_navy": re.sub(r"preset: \S+", "preset: navy", text, count=1),
        "dropout_1p5": re.sub(r"(\n( +)preset: a50\n)", r"\1\2specs: {dropout_probability: 1.5}\n", text, count=1),
    }


def cases() -> list[Case]:
    """Every generated input, in a fixed order."""
    bases = [("vehicle", "alpha", REPO / "examples/alpha/vehicle.yaml"),
             ("vehicle", "articulated", REPO / "examples/articulated_auv/vehicle.yaml"),
             ("mission", "survey", REPO / "examples/alpha/survey.yaml")]
    out: list[Case] = []
    for kind, tag, path in bases:
        data = path.read_bytes()
        text = data.decode("utf-8")
        variants = {**_appended(text), **_number_cases(text),
                    **(_mission_cases(text) if kind == "mission" else _vehicle_cases(text))}
        for name, body in variants.items():
            out.append(Case(f"{kind}_{tag}_{name}.yaml" if kind == "mission" else f"{kind}_{name}_{tag}.yaml",
                            kind, body.encode("utf-8")))
        for name, body in _byte_cases(data).items():
            out.append(Case(f"{kind}_{tag}_{name}.yaml", kind, body))
    for f in sorted(HAND_WRITTEN.iterdir()):
        out.append(Case(f.name, "mission" if f.name.startswith("mission") else "vehicle", f.read_bytes()))
    # A binary file handed over as a vehicle: the first bytes of a PNG (signature + IHDR length/type).
    out.append(Case("vehicle_binary.png", "vehicle", b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR"))
    return out


def write(folder: Path) -> list[tuple[Case, Path]]:
    """Writes every case into `folder` (with vehicle.yaml, the missions' vehicle, beside them)."""
    folder.mkdir(parents=True, exist_ok=True)
    shutil.copy(REPO / "examples/alpha/vehicle.yaml", folder / "vehicle.yaml")
    written = []
    for case in cases():
        path = folder / case.name
        path.write_bytes(case.data)
        written.append((case, path))
    # The file a mission variant names as its vehicle.
    (folder / "vehicle_recursive_alias.yaml").write_bytes(
        (REPO / "examples/alpha/vehicle.yaml").read_bytes() + b"zz: &r [1, *r]\n")
    return written


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: generate.py OUT_DIR")
    n = len(write(Path(sys.argv[1])))
    print(f"wrote {n} inputs to {sys.argv[1]}")
