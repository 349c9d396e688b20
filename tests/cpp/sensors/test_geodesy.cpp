// LocalNed against closed-form WGS84 values, GeographicLib's own ENU frame, and round trips.
#include <GeographicLib/LocalCartesian.hpp>
#include <gtest/gtest.h>

#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <random>

#include "mvp/core/error.hpp"
#include "mvp/sensors/geodesy.hpp"

namespace mvp {
namespace {

constexpr double kA = 6378137.0;              // WGS84 semi-major axis, m
constexpr double kF = 1.0 / 298.257223563;    // WGS84 flattening
constexpr double kE2 = kF * (2.0 - kF);       // first eccentricity squared
constexpr double kDeg = kPi / 180.0;

// Geodetic -> ECEF by the textbook formula (prime-vertical radius N).
Vector3 ecef(double lat_deg, double lon_deg, double h) {
  const double sp = std::sin(lat_deg * kDeg), cp = std::cos(lat_deg * kDeg);
  const double n = kA / std::sqrt(1.0 - kE2 * sp * sp);
  return {(n + h) * cp * std::cos(lon_deg * kDeg), (n + h) * cp * std::sin(lon_deg * kDeg),
          (n * (1.0 - kE2) + h) * sp};
}

TEST(LocalNed, DatumIsTheOriginAndHeightIsMinusDown) {
  const LocalNed ned(43.6, -70.2, 12.0);
  EXPECT_LT(ned.to_ned(43.6, -70.2, 12.0).norm(), 1e-9);
  const Vector3 up = ned.to_ned(43.6, -70.2, 112.0);
  EXPECT_NEAR(up.x(), 0.0, 1e-8);
  EXPECT_NEAR(up.y(), 0.0, 1e-8);
  EXPECT_NEAR(up.z(), -100.0, 1e-8);
}

TEST(LocalNed, DatumEcefMatchesTheClosedFormAndEverest) {
  // Mt Everest (GeographicLib's Geocentric example): ECEF (302, 5636, 2980) km.
  const LocalNed everest(27.99, 86.93, 8820.0);
  EXPECT_NEAR(everest.datum_ecef_m().x() / 1000.0, 302.0, 0.5);
  EXPECT_NEAR(everest.datum_ecef_m().y() / 1000.0, 5636.0, 0.5);
  EXPECT_NEAR(everest.datum_ecef_m().z() / 1000.0, 2980.0, 0.5);
  EXPECT_LT((everest.datum_ecef_m() - ecef(27.99, 86.93, 8820.0)).norm(), 1e-6);
  const LocalNed equator(0.0, 0.0, 0.0);
  EXPECT_NEAR(equator.datum_ecef_m().x(), kA, 1e-6);
}

TEST(LocalNed, SmallStepsFollowTheRadiiOfCurvature) {
  const double lat0 = 45.0;
  const LocalNed ned(lat0, 10.0, 0.0);
  const double s2 = std::pow(std::sin(lat0 * kDeg), 2);
  const double meridian = kA * (1.0 - kE2) / std::pow(1.0 - kE2 * s2, 1.5);  // M
  const double prime = kA / std::sqrt(1.0 - kE2 * s2);                      // N
  const double d = 1e-4;  // degrees: about 11 m
  const Vector3 north = ned.to_ned(lat0 + d, 10.0, 0.0);
  EXPECT_NEAR(north.x(), meridian * d * kDeg, 1e-4);
  EXPECT_NEAR(north.y(), 0.0, 1e-9);
  const Vector3 east = ned.to_ned(lat0, 10.0 + d, 0.0);
  EXPECT_NEAR(east.y(), prime * std::cos(lat0 * kDeg) * d * kDeg, 1e-4);
  EXPECT_NEAR(east.x(), 0.0, 1e-3);
  // The surface falls away below the tangent plane: 1 km north is about d²/(2R) = 8 cm down.
  const Vector3 far = ned.to_ned(lat0 + 1000.0 / (meridian * kDeg), 10.0, 0.0);
  EXPECT_NEAR(far.x(), 1000.0, 0.01);
  EXPECT_NEAR(far.z(), 1000.0 * 1000.0 / (2.0 * std::sqrt(meridian * prime)), 0.002);
}

TEST(LocalNed, AgreesWithGeographicLibEnuAndRoundTrips) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> lat(-85.0, 85.0), lon(-180.0, 180.0), h(-500.0, 500.0),
      off(-0.05, 0.05), dh(-200.0, 50.0);
  for (int i = 0; i < 200; ++i) {
    const double lat0 = lat(rng), lon0 = lon(rng), h0 = h(rng);
    const LocalNed ned(lat0, lon0, h0);
    const GeographicLib::LocalCartesian enu(lat0, lon0, h0);
    const double la = lat0 + off(rng), lo = std::clamp(lon0 + off(rng), -180.0, 180.0),
                 hh = h0 + dh(rng);
    double e, n, u;
    enu.Forward(la, lo, hh, e, n, u);
    const Vector3 p = ned.to_ned(la, lo, hh);
    EXPECT_NEAR(p.x(), n, 1e-6);
    EXPECT_NEAR(p.y(), e, 1e-6);
    EXPECT_NEAR(p.z(), -u, 1e-6);
    const GeodeticPosition back = ned.to_geodetic(p);
    EXPECT_NEAR(back.lat_deg, la, 1e-10);
    EXPECT_NEAR(back.lon_deg, lo, 1e-10);
    EXPECT_NEAR(back.h_m, hh, 1e-6);
  }
}

TEST(LocalNed, BadInputThrowsTypedErrorsNamingTheField) {
  try {
    LocalNed bad(91.0, 0.0, 0.0);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.issue().path, "datum.lat_deg");
    EXPECT_EQ(e.issue().value, "91");
  }
  EXPECT_THROW(LocalNed(0.0, 181.0, 0.0), InputError);
  EXPECT_THROW(LocalNed(0.0, 0.0, std::nan("")), InputError);
  const LocalNed ned(10.0, 20.0, 0.0);
  try {
    ned.to_ned(10.0, std::nan(""), 0.0);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.issue().path, "lon_deg");
  }
  EXPECT_THROW(ned.to_geodetic(Vector3(0.0, INFINITY, 0.0)), InputError);
  Vector3 out = Vector3::Constant(3.0);
  EXPECT_FALSE(ned.try_to_ned(-90.5, 0.0, 0.0, out));
  EXPECT_EQ(out, Vector3::Constant(3.0));
}

TEST(MagneticField, GivenFieldHasItsDeclinationInclinationAndIntensity) {
  const EarthMagneticField f = given_magnetic_field(5.0 * kDeg, 70.5 * kDeg, 50.5e-6);
  EXPECT_NEAR(f.field_ned_T.norm(), 50.5e-6, 1e-18);
  EXPECT_NEAR(std::atan2(f.field_ned_T.y(), f.field_ned_T.x()), 5.0 * kDeg, 1e-12);
  EXPECT_NEAR(std::atan2(f.field_ned_T.z(), f.field_ned_T.head<2>().norm()), 70.5 * kDeg, 1e-12);
  EXPECT_EQ(f.source, "given");
  EXPECT_THROW(given_magnetic_field(0.0, 2.0, 50e-6), InputError);
  EXPECT_THROW(given_magnetic_field(0.0, 1.0, 0.0), InputError);
  const EarthMagneticField d = default_magnetic_field();
  EXPECT_NEAR(d.declination_rad, 5.0 * kDeg, 1e-15);
  EXPECT_NE(d.source.find("not installed"), std::string::npos);
}

TEST(MagneticField, WithoutTheModelsDataTheDefaultFieldIsUsed) {
  // GeographicLib reads its magnetic models from $GEOGRAPHICLIB_MAGNETIC_PATH first: an empty
  // directory there has none, so the model is absent and the default field stands in.
  const auto dir = std::filesystem::temp_directory_path() / "mvp_no_magnetic_models";
  std::filesystem::create_directories(dir);
  const char* old = std::getenv("GEOGRAPHICLIB_MAGNETIC_PATH");
  const std::string saved = old ? old : "";
  ::setenv("GEOGRAPHICLIB_MAGNETIC_PATH", dir.c_str(), 1);
  const auto model = magnetic_model_field(GeodeticPosition{55.7, 12.6, 0.0}, 2025.0);
  const EarthMagneticField f = earth_magnetic_field(GeodeticPosition{55.7, 12.6, 0.0}, 2025.0);
  if (old) ::setenv("GEOGRAPHICLIB_MAGNETIC_PATH", saved.c_str(), 1);
  else ::unsetenv("GEOGRAPHICLIB_MAGNETIC_PATH");
  EXPECT_FALSE(model.has_value());
  EXPECT_EQ(f.source, default_magnetic_field().source);
  EXPECT_THROW(magnetic_model_field(GeodeticPosition{95.0, 0.0, 0.0}, 2025.0), InputError);
}

}  // namespace
}  // namespace mvp
