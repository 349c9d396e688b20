"""A client of ``mvp-vehicle``'s operator channel: JSON lines over its Unix socket (or its TCP port
on 127.0.0.1), as docs/vehicle_program.md describes them.

>>> from mvp_gnc.operator import OperatorClient
>>> with OperatorClient("/run/mvp-vehicle/operator.sock",
...                     token_file="/etc/mvp-vehicle/operator.token") as op:    # doctest: +SKIP
...     op.state()["helm"]
...     op.helm("survey")
'gps_fix'

From a shell: ``python -m mvp_gnc.operator --socket PATH --token-file FILE state`` (``--help``
lists the commands). Every command but ``state`` needs the token; the channel refuses the others.
"""
from __future__ import annotations

import argparse
import json
import os
import socket
import stat
import sys
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

__all__ = ["OperatorClient", "OperatorError", "read_token", "main"]


class OperatorError(RuntimeError):
    """The channel refused a message (its ``error`` text is the message) or closed the connection."""


def read_token(path: str | os.PathLike[str]) -> str:
    """The operator token from its file, which must be readable by its owner only (mode 0600 or
    0400), as ``mvp-vehicle`` requires of its own copy.

    Raises
    ------
    PermissionError
        If group or others have any access to the file (the message names the file and its mode).
    """
    p = Path(path)
    mode = stat.S_IMODE(p.stat().st_mode)
    if mode & 0o077:
        raise PermissionError(f"{p} = mode {mode:04o}: expected mode 0600 (readable by its owner only: chmod 600 {p})")
    return p.read_text().strip()


class OperatorClient:
    """One connection to the channel.

    Parameters
    ----------
    socket_path : str or path, optional
        The channel's Unix socket (links.yaml ``operator.socket``).
    port : int, optional
        Or its TCP port on 127.0.0.1 (``operator.tcp_port``).
    token, token_file : str, optional
        The operator token, or the file holding it (read with `read_token`).
    timeout_s : float
        How long to wait for an answer, s.
    """

    def __init__(self, socket_path: str | os.PathLike[str] | None = None, *, port: int | None = None,
                 token: str | None = None, token_file: str | os.PathLike[str] | None = None,
                 timeout_s: float = 5.0) -> None:
        if (socket_path is None) == (port is None):
            raise ValueError("OperatorClient: give either socket_path or port")
        if token is None and token_file is not None:
            token = read_token(token_file)
        self._token = token
        self._id = 0
        self._buffer = b""
        if socket_path is not None:
            self._sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
            address: Any = os.fspath(socket_path)
        else:
            self._sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
            address = ("127.0.0.1", int(port))  # type: ignore[arg-type]
        self._sock.settimeout(timeout_s)
        self._sock.connect(address)

    def close(self) -> None:
        """Closes the connection."""
        self._sock.close()

    def __enter__(self) -> "OperatorClient":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _line(self) -> str:
        while b"\n" not in self._buffer:
            chunk = self._sock.recv(65536)
            if not chunk:
                raise OperatorError("the operator channel closed the connection")
            self._buffer += chunk
        line, _, self._buffer = self._buffer.partition(b"\n")
        return line.decode("utf-8", "replace")

    def request(self, message: Mapping[str, Any], *, check: bool = True) -> dict[str, Any]:
        """Sends one message (the token and an id added) and returns the channel's answer.

        Parameters
        ----------
        message : mapping
            At least ``{"cmd": ...}``.
        check : bool
            Raise OperatorError when the answer has ``"ok": false``.
        """
        self._id += 1
        body = dict(message)
        body.setdefault("id", self._id)
        if body.get("cmd") != "state" and self._token is not None:
            body.setdefault("token", self._token)
        self._sock.sendall((json.dumps(body, separators=(",", ":")) + "\n").encode())
        while True:
            answer = json.loads(self._line())
            if answer.get("id") in (body["id"], None):
                break
        if check and not answer.get("ok", False):
            raise OperatorError(answer.get("error", "refused"))
        return answer

    def state(self) -> dict[str, Any]:
        """The vehicle's state as the loop last published it: ``time_s``, ``helm`` (state name),
        ``mode``, ``pose`` (x y z m NED, roll pitch yaw rad; numpy (6,)), ``velocity`` (u v w m/s,
        p q r rad/s, body FRD; numpy (6,)), ``link``, ``navigation``, ``awaiting_operator``,
        ``teleop``, ``power`` (port: on)."""
        s = self.request({"cmd": "state"})
        for key in ("pose", "velocity"):
            s[key] = np.array([np.nan if v is None else v for v in s[key]], dtype=float).reshape(6)
        return s

    def helm(self, state: str) -> dict[str, Any]:
        """Asks the helm for `state` (refused when it is not an allowed transition)."""
        return self.request({"cmd": "helm", "state": state})

    def start(self) -> dict[str, Any]:
        """Asks for links.yaml's ``operator.start_state``."""
        return self.request({"cmd": "start"})

    def stop(self) -> dict[str, Any]:
        """Asks for links.yaml's ``operator.stop_state``."""
        return self.request({"cmd": "stop"})

    def abort(self) -> dict[str, Any]:
        """The helm's fail state; without one, zero thrust until a helm request."""
        return self.request({"cmd": "abort"})

    def teleop(self, mode: str, setpoint: Mapping[str, float], duration_s: float | None = None) -> dict[str, Any]:
        """Overrides the helm's setpoints of some DOFs of control `mode` for `duration_s` s (at most
        ``operator.teleop_max_s``; send again to hold longer). `setpoint` maps DOF names (``u``,
        ``yaw``, ...) to values in the DOF's units (m, rad, m/s, rad/s)."""
        msg: dict[str, Any] = {"cmd": "teleop", "mode": mode, "setpoint": {k: float(v) for k, v in setpoint.items()}}
        if duration_s is not None:
            msg["duration_s"] = float(duration_s)
        return self.request(msg)

    def teleop_stop(self) -> dict[str, Any]:
        """Gives the setpoints back to the helm now."""
        return self.request({"cmd": "teleop_stop"})

    def power(self, port: str, on: bool) -> dict[str, Any]:
        """Switches a payload port (links.yaml ``power.ports``)."""
        return self.request({"cmd": "power", "port": port, "on": bool(on)})


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m mvp_gnc.operator``: one command to the channel, its answer printed as JSON."""
    ap = argparse.ArgumentParser(prog="python -m mvp_gnc.operator", description=__doc__.split("\n\n")[0])
    where = ap.add_mutually_exclusive_group(required=True)
    where.add_argument("--socket", help="the channel's Unix socket")
    where.add_argument("--port", type=int, help="its TCP port on 127.0.0.1")
    ap.add_argument("--token-file", help="the operator token's file (mode 0600)")
    ap.add_argument("--timeout", type=float, default=5.0, help="seconds to wait for an answer")
    sub = ap.add_subparsers(dest="cmd", required=True)
    sub.add_parser("state")
    sub.add_parser("start")
    sub.add_parser("stop")
    sub.add_parser("abort")
    sub.add_parser("teleop_stop")
    h = sub.add_parser("helm")
    h.add_argument("state")
    t = sub.add_parser("teleop", help="teleop MODE DOF=VALUE ... [--duration S]")
    t.add_argument("mode")
    t.add_argument("setpoints", nargs="+", metavar="DOF=VALUE")
    t.add_argument("--duration", type=float)
    p = sub.add_parser("power")
    p.add_argument("power_port", metavar="PORT")
    p.add_argument("switch", choices=["on", "off"])
    a = ap.parse_args(argv)
    try:
        with OperatorClient(a.socket, port=a.port, token_file=a.token_file, timeout_s=a.timeout) as op:
            if a.cmd == "helm":
                answer = op.helm(a.state)
            elif a.cmd == "teleop":
                sp = {}
                for item in a.setpoints:
                    dof, _, value = item.partition("=")
                    sp[dof] = float(value)
                answer = op.teleop(a.mode, sp, a.duration)
            elif a.cmd == "power":
                answer = op.power(a.power_port, a.switch == "on")
            else:
                answer = op.request({"cmd": a.cmd})
    except (OperatorError, OSError, ValueError) as e:
        print(f"mvp_gnc.operator: {e}", file=sys.stderr)
        return 1
    print(json.dumps(answer))
    return 0


if __name__ == "__main__":
    sys.exit(main())
