#include "mvp/sensors/geodesy.hpp"

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/MagneticModel.hpp>

#include <cmath>
#include <exception>

#include "mvp/core/error.hpp"

namespace mvp {
namespace {

constexpr double kDegToRad = kPi / 180.0;

bool valid_lat(double v) noexcept { return std::isfinite(v) && v >= -90.0 && v <= 90.0; }
bool valid_lon(double v) noexcept { return std::isfinite(v) && v >= -180.0 && v <= 180.0; }

void check_geodetic(const char* prefix, double lat_deg, double lon_deg, double h_m) {
  const std::string p(prefix);
  if (!valid_lat(lat_deg))
    throw InputError(p + "lat_deg", format_number(lat_deg), "must be a latitude in [-90, 90] degrees");
  if (!valid_lon(lon_deg))
    throw InputError(p + "lon_deg", format_number(lon_deg),
                     "must be a longitude in [-180, 180] degrees");
  if (!std::isfinite(h_m)) throw InputError(p + "h_m", format_number(h_m), "must be finite");
}

// GeographicLib's Geocentric::WGS84() is a function-local static: built once, then only read, and
// its Forward / Reverse work on the stack (no allocation).
const GeographicLib::Geocentric& earth() { return GeographicLib::Geocentric::WGS84(); }

}  // namespace

LocalNed::LocalNed(double lat_deg, double lon_deg, double h_m) {
  check_geodetic("datum.", lat_deg, lon_deg, h_m);
  datum_ = GeodeticPosition{lat_deg, lon_deg, h_m};
  earth().Forward(lat_deg, lon_deg, h_m, origin_ecef_.x(), origin_ecef_.y(), origin_ecef_.z());
  const double sp = std::sin(lat_deg * kDegToRad), cp = std::cos(lat_deg * kDegToRad);
  const double sl = std::sin(lon_deg * kDegToRad), cl = std::cos(lon_deg * kDegToRad);
  ecef_to_ned_ << -sp * cl, -sp * sl, cp,  //
      -sl, cl, 0.0,                        //
      -cp * cl, -cp * sl, -sp;
}

bool LocalNed::try_to_ned(double lat_deg, double lon_deg, double h_m, Vector3& out) const noexcept {
  if (!valid_lat(lat_deg) || !valid_lon(lon_deg) || !std::isfinite(h_m)) return false;
  Vector3 ecef;
  earth().Forward(lat_deg, lon_deg, h_m, ecef.x(), ecef.y(), ecef.z());
  out = ecef_to_ned_ * (ecef - origin_ecef_);
  return true;
}

bool LocalNed::try_to_geodetic(const Vector3& ned_m, GeodeticPosition& out) const noexcept {
  if (!ned_m.allFinite()) return false;
  const Vector3 ecef = origin_ecef_ + ecef_to_ned_.transpose() * ned_m;
  earth().Reverse(ecef.x(), ecef.y(), ecef.z(), out.lat_deg, out.lon_deg, out.h_m);
  return true;
}

Vector3 LocalNed::to_ned(double lat_deg, double lon_deg, double h_m) const {
  check_geodetic("", lat_deg, lon_deg, h_m);
  Vector3 out;
  try_to_ned(lat_deg, lon_deg, h_m, out);
  return out;
}

GeodeticPosition LocalNed::to_geodetic(const Vector3& ned_m) const {
  GeodeticPosition out;
  if (!try_to_geodetic(ned_m, out)) {
    throw InputError("ned_m", "(" + format_number(ned_m.x()) + ", " + format_number(ned_m.y()) +
                                  ", " + format_number(ned_m.z()) + ")",
                     "must be finite");
  }
  return out;
}

std::optional<EarthMagneticField> magnetic_model_field(const GeodeticPosition& p, double year) {
  check_geodetic("position.", p.lat_deg, p.lon_deg, p.h_m);
  if (!std::isfinite(year)) throw InputError("year", format_number(year), "must be a finite decimal year");
  try {
    const std::string name = GeographicLib::MagneticModel::DefaultMagneticName();
    const GeographicLib::MagneticModel model(name);
    double be = 0.0, bn = 0.0, bu = 0.0;  // nT, east north up
    model(year, p.lat_deg, p.lon_deg, p.h_m, be, bn, bu);
    EarthMagneticField f;
    f.field_ned_T = Vector3(bn, be, -bu) * 1e-9;
    f.total_T = f.field_ned_T.norm();
    f.declination_rad = std::atan2(f.field_ned_T.y(), f.field_ned_T.x());
    f.inclination_rad = std::atan2(f.field_ned_T.z(), f.field_ned_T.head<2>().norm());
    f.source = "GeographicLib MagneticModel " + model.MagneticModelName() + " (" + model.MagneticModelDirectory() +
               "), year " + format_number(year);
    return f;
  } catch (const std::exception&) {  // GeographicErr: the model's files are not there
    return std::nullopt;
  }
}

EarthMagneticField given_magnetic_field(double d, double i, double total_T, const std::string& source) {
  if (!std::isfinite(d)) throw InputError("declination_rad", format_number(d), "must be finite");
  if (!(std::isfinite(i) && std::fabs(i) <= kPi / 2))
    throw InputError("inclination_rad", format_number(i), "must be in [-pi/2, pi/2]");
  if (!(std::isfinite(total_T) && total_T > 0.0))
    throw InputError("total_T", format_number(total_T), "must be > 0 and finite, T");
  EarthMagneticField f;
  f.declination_rad = d;
  f.inclination_rad = i;
  f.total_T = total_T;
  f.field_ned_T = total_T * Vector3(std::cos(i) * std::cos(d), std::cos(i) * std::sin(d), std::sin(i));
  f.source = source;
  return f;
}

namespace {
constexpr double kDefaultDeclination_rad = 5.0 * kDegToRad, kDefaultInclination_rad = 70.5 * kDegToRad,
                 kDefaultIntensity_T = 50.5e-6;
}  // namespace

Vector3 default_magnetic_field_ned_T() noexcept {
  const double d = kDefaultDeclination_rad, i = kDefaultInclination_rad;
  return kDefaultIntensity_T * Vector3(std::cos(i) * std::cos(d), std::cos(i) * std::sin(d), std::sin(i));
}

EarthMagneticField default_magnetic_field() {
  return given_magnetic_field(kDefaultDeclination_rad, kDefaultInclination_rad, kDefaultIntensity_T,
                              "given (GeographicLib's magnetic model data not installed): the simulator's default "
                              "field, D = +5 deg, I = 70.5 deg, F = 50.5 uT");
}

EarthMagneticField earth_magnetic_field(const GeodeticPosition& p, double year) {
  if (auto f = magnetic_model_field(p, year)) return *f;
  return default_magnetic_field();
}

}  // namespace mvp
