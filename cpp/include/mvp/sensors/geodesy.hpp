#pragma once
// Geodetic ↔ local NED coordinates about a datum on the WGS84 ellipsoid.
//
// A point is given by its geodetic latitude φ and longitude λ (degrees, WGS84) and its height h above
// the ellipsoid (m; negative below it, e.g. a vehicle under water at a datum on the sea surface has
// h ≈ −depth). The local frame is the tangent plane at the datum (φ0, λ0, h0): x north, y east,
// z down (NED), metres. The conversion is exact (no flat-earth approximation): geodetic → ECEF
// (GeographicLib::Geocentric), minus the datum's ECEF position, rotated into the datum's NED axes:
//   p_ned = R_ecef→ned(φ0, λ0) · (ecef(φ, λ, h) − ecef(φ0, λ0, h0)),
//   R_ecef→ned rows: north = (−sφ0 cλ0, −sφ0 sλ0, cφ0), east = (−sλ0, cλ0, 0),
//                    down = (−cφ0 cλ0, −cφ0 sλ0, −sφ0).
// (GeographicLib::LocalCartesian gives the same point in ENU: east, north, up.)

#include <optional>
#include <string>

#include "mvp/core/types.hpp"

namespace mvp {

/// A geodetic position: WGS84 latitude and longitude in degrees, height above the ellipsoid in m.
struct GeodeticPosition {
  double lat_deg = 0.0;  ///< latitude, degrees in [−90, 90], north positive
  double lon_deg = 0.0;  ///< longitude, degrees in [−180, 180], east positive
  double h_m = 0.0;      ///< height above the WGS84 ellipsoid, m (up positive)
};

/// Local NED (north-east-down, metres) coordinates about a geodetic datum.
class LocalNed {
 public:
  /// The datum: the origin of the local frame. Throws InputError (field `datum.lat_deg`, ...) for a
  /// latitude outside [−90, 90], a longitude outside [−180, 180] or a non-finite value.
  LocalNed(double lat_deg, double lon_deg, double h_m);
  explicit LocalNed(const GeodeticPosition& datum)
      : LocalNed(datum.lat_deg, datum.lon_deg, datum.h_m) {}

  const GeodeticPosition& datum() const noexcept { return datum_; }

  /// NED position (m) of a geodetic point. Throws InputError (fields `lat_deg`, `lon_deg`, `h_m`)
  /// for values out of range or not finite.
  Vector3 to_ned(double lat_deg, double lon_deg, double h_m) const;
  Vector3 to_ned(const GeodeticPosition& point) const {
    return to_ned(point.lat_deg, point.lon_deg, point.h_m);
  }
  /// Geodetic position of a local NED point (m). Throws InputError (field `ned_m`) if not finite.
  GeodeticPosition to_geodetic(const Vector3& ned_m) const;

  /// Real-time forms: no exception, no allocation; false (and `out` untouched) for input that the
  /// checked forms would reject.
  bool try_to_ned(double lat_deg, double lon_deg, double h_m, Vector3& out) const noexcept;
  bool try_to_geodetic(const Vector3& ned_m, GeodeticPosition& out) const noexcept;

  /// R_ecef→ned of the datum (rows: north, east, down unit vectors in ECEF).
  const Matrix3& ecef_to_ned() const noexcept { return ecef_to_ned_; }
  /// The datum's ECEF position, m.
  const Vector3& datum_ecef_m() const noexcept { return origin_ecef_; }

 private:
  GeodeticPosition datum_;
  Vector3 origin_ecef_;
  Matrix3 ecef_to_ned_;
};

/// The Earth's main magnetic field at a place: NED components (T), declination D (rad, east of
/// true north positive), inclination I (rad, down from horizontal), total intensity F (T), and
/// where it came from: B = F (cos I cos D, cos I sin D, sin I).
struct EarthMagneticField {
  Vector3 field_ned_T = Vector3::Zero();
  double declination_rad = 0.0, inclination_rad = 0.0, total_T = 0.0;
  std::string source;  ///< "GeographicLib MagneticModel <name> (<path>), year Y" or "given ..."
};

/// GeographicLib's MagneticModel (its default model, e.g. wmm2020, read from its default data
/// directory or $GEOGRAPHICLIB_MAGNETIC_PATH) at a point and a decimal year; nullopt when the
/// model's data is not installed. Setup code (reads files; allocates).
std::optional<EarthMagneticField> magnetic_model_field(const GeodeticPosition& position, double year);

/// A field from a given declination and inclination (rad) and total intensity (T). Throws
/// InputError for non-finite values, |I| > π/2 or F <= 0.
EarthMagneticField given_magnetic_field(double declination_rad, double inclination_rad, double total_T,
                                        const std::string& source = "given");

/// The field the simulated magnetometer sees when the model's data is not installed: about the
/// WMM's at the simulator's default datum (55.7 N, 12.6 E, near Copenhagen, 2025): D = +5°,
/// I = 70.5°, F = 50.5 µT.
EarthMagneticField default_magnetic_field();
/// default_magnetic_field()'s NED components, T (noexcept, no allocation: a settings default).
Vector3 default_magnetic_field_ned_T() noexcept;

/// The model's field where its data is installed, else default_magnetic_field().
EarthMagneticField earth_magnetic_field(const GeodeticPosition& position, double year);

}  // namespace mvp
