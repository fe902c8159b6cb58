#include "terrain_speed_arbiter/core/terrain/track_profile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include <unistd.h>

namespace tsa {
namespace {

TEST(ParseProfileCsv, ReadsTwoTrackFile) {
  const auto result = ParseProfileCsv("s,z_left,z_right\n0,0.1,0.2\n0.05,0.3,0.4\n0.1,0.5,nan\n");
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  const TrackProfiles& p = result.profiles;
  EXPECT_FALSE(p.single_track);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_NEAR(p.ds_m, 0.05, 1e-12);
  EXPECT_DOUBLE_EQ(p.z_right_m[1], 0.4);
  EXPECT_TRUE(std::isnan(p.z_right_m[2]));
  EXPECT_NEAR(p.valid_fraction(), 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(p.length_m(), 0.1, 1e-12);
}

TEST(ParseProfileCsv, SingleTrackFileFeedsBothTracks) {
  const auto result = ParseProfileCsv("# comment\ns,z\n1.0,0.25\n1.5,0.5\n");
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  EXPECT_TRUE(result.profiles.single_track);
  EXPECT_DOUBLE_EQ(result.profiles.s_start_m, 1.0);
  EXPECT_EQ(result.profiles.z_left_m, result.profiles.z_right_m);
}

TEST(ParseProfileCsv, RejectsMalformedInputWithAReason) {
  struct Case {
    const char* text;
    const char* reason_part;
  };
  const Case cases[] = {
      {"", "no header"},
      {"x,y\n0,1\n", "expected header"},
      {"s,z\n0,1\n", "at least 2 samples"},
      {"s,z\n0,1\n0.1\n", "expected 2 columns"},
      {"s,z\n0,1\n0.1,abc\n", "not a number"},
      {"s,z\n0,1\n0.1,inf\n", "must be finite"},
      {"s,z\nnan,1\n0.1,1\n", "must be finite"},
      {"s,z\n0.2,1\n0.1,1\n", "s must increase"},
      {"s,z\n0,1\n0.1,1\n0.3,1\n0.4,1\n", "uniform"},
      {"s,z\n0,1\n0,1\n", "s must increase"},
      // Found with fuzz/profile_csv's consistency property: ds = inf passed every uniformity check
      // and the profile came back "ok" but inconsistent (ds_m not finite).
      {"s,z\n-1e308,0\n1e308,0\n", "s spans more than a double can hold"},
      {"s,z_left,z_right\n-1.5e308,0,0\n0,0,0\n1.5e308,0,0\n", "s spans more than a double can hold"},
  };
  for (const Case& c : cases) {
    const auto result = ParseProfileCsv(c.text);
    EXPECT_FALSE(result.status.ok) << c.text;
    EXPECT_NE(result.status.reason.find(c.reason_part), std::string::npos)
        << "for input '" << c.text << "' got reason: " << result.status.reason;
  }
}

TEST(WriteProfileCsv, RoundTripsThroughTheFile) {
  TrackProfiles profiles;
  profiles.s_start_m = 0.0;
  profiles.ds_m = 0.05;
  for (int i = 0; i < 2001; ++i) {
    profiles.z_left_m.push_back(0.01 * std::sin(0.3 * i));
    profiles.z_right_m.push_back(i == 7 ? std::nan("") : 0.02 * std::cos(0.2 * i));
  }
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("tsa_profile_roundtrip_" + std::to_string(::getpid()) + ".csv"))
                               .string();
  WriteProfileCsv(path, profiles);
  const auto result = ReadProfileCsv(path);
  std::filesystem::remove(path);
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  ASSERT_EQ(result.profiles.size(), profiles.size());
  EXPECT_NEAR(result.profiles.ds_m, 0.05, 1e-9);
  EXPECT_TRUE(std::isnan(result.profiles.z_right_m[7]));
  EXPECT_NEAR(result.profiles.z_left_m[1234], profiles.z_left_m[1234], 1e-9);
}

TEST(WriteProfileCsv, RefusesInconsistentProfiles) {
  TrackProfiles profiles;
  profiles.ds_m = 0.1;
  profiles.z_left_m = {0.0, 1.0};
  profiles.z_right_m = {0.0};
  EXPECT_THROW(WriteProfileCsv("/nonexistent/never_written.csv", profiles), std::invalid_argument);
}

TEST(ReadProfileCsv, MissingFileFailsWithItsName) {
  const auto result = ReadProfileCsv("/nonexistent/profile.csv");
  EXPECT_FALSE(result.status.ok);
  EXPECT_NE(result.status.reason.find("/nonexistent/profile.csv"), std::string::npos);
}

}  // namespace
}  // namespace tsa
