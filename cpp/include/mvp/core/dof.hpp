#pragma once
// The 12 degrees of freedom in MVP's order (DESIGN.md): world pose x y z roll pitch yaw (NED, ZYX
// Euler), then body velocities u v w p q r (FRD). Vectors and matrix rows over DOFs use this order.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mvp {

enum class Dof : std::uint8_t { x, y, z, roll, pitch, yaw, u, v, w, p, q, r };

constexpr int kNumDofs = 12;
constexpr std::array<Dof, kNumDofs> kAllDofs = {Dof::x,   Dof::y, Dof::z, Dof::roll,
                                                Dof::pitch, Dof::yaw, Dof::u, Dof::v,
                                                Dof::w,   Dof::p, Dof::q, Dof::r};

constexpr int index(Dof dof) noexcept { return static_cast<int>(dof); }
/// Canonical name (`x` ... `r`).
const char* to_string(Dof dof) noexcept;
/// Canonical name or alias (`surge`=u, `sway`=v, `heave`=w, `depth`=z, `heading`=yaw).
std::optional<Dof> parse_dof(std::string_view name) noexcept;
/// As parse_dof, throwing InputError naming `path` when the name is not a DOF.
Dof dof_from_string(std::string_view name, const std::string& path = "dof");
/// roll, pitch and yaw: the DOFs whose errors wrap at ±π.
constexpr bool is_angle(Dof dof) noexcept {
  return dof == Dof::roll || dof == Dof::pitch || dof == Dof::yaw;
}
/// x ... yaw: DOFs in the world (NED) frame; the others are body-frame velocities.
constexpr bool is_world(Dof dof) noexcept { return index(dof) < 6; }

/// A set of DOFs (a control mode's), iterated in DOF order.
class DofSet {
 public:
  constexpr DofSet() noexcept = default;
  DofSet(std::initializer_list<Dof> dofs) noexcept {
    for (Dof d : dofs) insert(d);
  }
  constexpr void insert(Dof d) noexcept { bits_ |= static_cast<std::uint16_t>(1u << index(d)); }
  constexpr void erase(Dof d) noexcept { bits_ &= static_cast<std::uint16_t>(~(1u << index(d))); }
  constexpr bool contains(Dof d) const noexcept { return (bits_ >> index(d)) & 1u; }
  constexpr int size() const noexcept {
    int n = 0;
    for (int i = 0; i < kNumDofs; ++i) n += (bits_ >> i) & 1u;
    return n;
  }
  constexpr bool empty() const noexcept { return bits_ == 0; }
  constexpr std::uint16_t bits() const noexcept { return bits_; }
  constexpr bool operator==(const DofSet& o) const noexcept { return bits_ == o.bits_; }
  constexpr bool operator!=(const DofSet& o) const noexcept { return bits_ != o.bits_; }
  /// The members in DOF order.
  std::vector<Dof> to_vector() const;
  /// `{z, u, pitch, yaw}`
  std::string to_string() const;

 private:
  std::uint16_t bits_ = 0;
};

}  // namespace mvp
