// The scene file: defaults, validation messages (exact text and line:column),
// flock expansion, and the malformed files in tests/bad_scenes/.
#include "scene/scene.h"

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <set>
#include <string>

#include "motion/species.h"
#include "scene/toml_guard.h"

namespace wingbeat::scene {
namespace {

namespace fs = std::filesystem;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kPinnedPhase0 = 3.0727626424540815;

// A straight 30 m route along +Z, its control points evenly spaced.
const std::string kBird = "[[bird]]\nroute = [[0,0,0],[0,0,10],[0,0,20],[0,0,30]]\n";

// The message parse_scene throws for `text`, or "" when it loads.
std::string error_of(const std::string& text, const std::string& path = "scenes/x.toml") {
  try {
    parse_scene(text, path);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_ERROR(text, fragment)                             \
  do {                                                           \
    const std::string message_ = error_of(text);                 \
    EXPECT_NE(message_.find(fragment), std::string::npos)        \
        << "message: " << message_ << "\nwanted:  " << fragment; \
  } while (0)

fs::path temp_dir() {
  const char* env = std::getenv("WINGBEAT_TEST_TMP");
  fs::path dir = fs::path(env ? env : fs::temp_directory_path().string()) / "scene_test";
  fs::create_directories(dir);
  return dir;
}

fs::path write_file(const std::string& name, const std::string& bytes) {
  const fs::path path = temp_dir() / name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

TEST(Scene, MinimalSceneHasDefaults) {
  const SceneDesc s = parse_scene(kBird, "scenes/glide.toml");
  EXPECT_EQ(s.path, "scenes/glide.toml");
  EXPECT_EQ(s.name, "glide");
  EXPECT_EQ(s.clip.fps, 24);
  ASSERT_EQ(s.birds.size(), 1u);
  EXPECT_EQ(s.bird_names, std::vector<std::string>{"bird0"});
  EXPECT_EQ(s.birds[0].species.name, "gull");
  EXPECT_EQ(s.birds[0].model, motion::Model::Natural);
  EXPECT_EQ(s.birds[0].route_kind, motion::RouteKind::Bezier);
  EXPECT_EQ(s.birds[0].route_points.size(), 4u);
  EXPECT_EQ(s.birds[0].speed_mps, 0);  // 0 = the species' cruise speed
  EXPECT_FALSE(s.birds[0].frequency_hz.has_value());
  // No [camera]: follow the first bird at the offset scaled to its span.
  EXPECT_EQ(s.camera.mode, CameraDesc::Mode::Follow);
  EXPECT_EQ(s.camera.follow_bird, 0);
  EXPECT_FALSE(s.camera.follow_offset.has_value());
  EXPECT_NEAR(s.camera.fov_rad, 40 * kDeg, 1e-12);
  EXPECT_EQ(s.render.width, 960);
  EXPECT_EQ(s.render.height, 540);
  EXPECT_EQ(s.render.spp, 16);
  EXPECT_EQ(s.render.shutter, 0.5);
  EXPECT_EQ(s.render.time_steps, 5);
  EXPECT_EQ(s.render.seed, 0u);
  EXPECT_EQ(s.render.isa, "");
  EXPECT_EQ(s.ground.kind, GroundDesc::Kind::Checker);
  EXPECT_EQ(s.sky.kind, SkyDesc::Kind::Gradient);
  EXPECT_NEAR(s.sun.elevation_rad, 45 * kDeg, 1e-12);
  EXPECT_NEAR(s.sun.azimuth_rad, 135 * kDeg, 1e-12);
  EXPECT_EQ(s.output.pattern, "out/glide/frame.####.png");
  EXPECT_EQ(s.output.format, OutputDesc::Format::Png);
  EXPECT_TRUE(s.output.alpha);
  EXPECT_FALSE(s.output.pattern_pos.known());
}

TEST(Scene, SunDirectionMeasuresAzimuthFromZTowardsX) {
  const SceneDesc s = parse_scene(kBird + "[sun]\nelevation = 0\nazimuth = 90\n", "a.toml");
  EXPECT_NEAR(s.sun.direction().x, 1, 1e-12);
  EXPECT_NEAR(s.sun.direction().y, 0, 1e-12);
  EXPECT_NEAR(s.sun.direction().z, 0, 1e-12);
  const SceneDesc w = parse_scene(kBird + "[sun]\nazimuth = -90\n", "a.toml");
  EXPECT_NEAR(w.sun.azimuth_rad, 270 * kDeg, 1e-12);
}

TEST(Scene, DerivedDurationIsTheSlowestBirdsFlight) {
  // 30 m at the gull's 12 m/s cruise is 2.5 s, 60 frames at 24 fps.
  const SceneDesc s = parse_scene(kBird, "a.toml");
  EXPECT_TRUE(s.duration_derived);
  EXPECT_EQ(s.clip.frame_count, 60);
  // A second bird at 6 m/s takes 5 s.
  const SceneDesc two = parse_scene(kBird + kBird + "speed = 6\n", "a.toml");
  EXPECT_EQ(two.clip.frame_count, 120);
}

TEST(Scene, PaperBirdsCountFiveSecondsWhenTheClipIsDerived) {
  const SceneDesc s = parse_scene(kBird + "model = \"paper\"\n", "a.toml");
  EXPECT_EQ(s.clip.frame_count, 120);
}

TEST(Scene, DurationBecomesRoundedFrameCount) {
  EXPECT_EQ(parse_scene("[clip]\nduration = 5\n" + kBird, "a.toml").clip.frame_count, 120);
  EXPECT_EQ(parse_scene("[clip]\nduration = 1.02\nfps = 50\n" + kBird, "a.toml").clip.frame_count,
            51);
  // Never fewer than 2 frames.
  EXPECT_EQ(parse_scene("[clip]\nduration = 0.001\n" + kBird, "a.toml").clip.frame_count, 2);
  const SceneDesc f = parse_scene("[clip]\nframes = 7\nfps = 30\nname = \"x\"\n" + kBird, "a.toml");
  EXPECT_EQ(f.clip.frame_count, 7);
  EXPECT_EQ(f.clip.fps, 30);
  EXPECT_EQ(f.name, "x");
  EXPECT_FALSE(f.duration_derived);
  EXPECT_EQ(f.clip_pos.line, 2u);
  EXPECT_EQ(f.clip_pos.column, 10u);
}

TEST(Scene, DurationAndFramesTogetherAreAnError) {
  EXPECT_ERROR("[clip]\nduration = 5\nframes = 10\n" + kBird,
               "scenes/x.toml:3:10: error: clip.frames: give either clip.duration or clip.frames, "
               "not both");
}

TEST(Scene, TooManyFramesIsAnError) {
  EXPECT_ERROR("[clip]\nduration = 100000\n" + kBird,
               ":2:12: error: clip.duration: 100000 s at 24 fps is more than 1000000 frames");
}

TEST(Scene, UnknownKeySuggestsNearest) {
  EXPECT_ERROR(kBird + "sped = 3\n",
               "scenes/x.toml:3:1: error: bird[0].sped: unknown key; did you mean 'speed'?");
}

TEST(Scene, UnknownKeyWithoutNearMatchListsKnownKeys) {
  const std::string m = error_of(kBird + "wobble = 3\n");
  EXPECT_NE(m.find(":3:1: error: bird[0].wobble: unknown key (known: name, species"),
            std::string::npos)
      << m;
  EXPECT_EQ(m.find("did you mean"), std::string::npos) << m;
}

TEST(Scene, UnknownTableSuggestsNearest) {
  EXPECT_ERROR(kBird + "[rendr]\nspp = 4\n",
               "scenes/x.toml:3:2: error: rendr: unknown table; did you mean 'render'?");
}

TEST(Scene, WrongTypeSaysWhatWasExpectedAndFound) {
  EXPECT_ERROR(kBird + "\nspeed = \"abc\"\n",
               "scenes/x.toml:4:9: error: bird[0].speed: expected a number, found string \"abc\"");
  EXPECT_ERROR(kBird + "[render]\nspp = 1.5\n",
               ":4:7: error: render.spp: expected an integer, found float 1.5");
  EXPECT_ERROR(kBird + "[render]\ndraw_route = \"yes\"\n",
               ":4:14: error: render.draw_route: expected true or false, found string \"yes\"");
  EXPECT_ERROR("bird = 3\n",
               ":1:8: error: bird: expected an array of tables [[bird]], found integer 3");
  EXPECT_ERROR("sun = 4\n" + kBird, ":1:7: error: sun: expected a table, found integer 4");
}

TEST(Scene, VectorElementsAreNamedByIndex) {
  EXPECT_ERROR(kBird + "[camera]\nposition = [0, \"a\", 0]\nlook_at = [0, 0, 1]\n",
               ":4:16: error: camera.position[1]: expected a number, found string \"a\"");
  EXPECT_ERROR(
      kBird + "[camera]\nposition = [0, 0]\n",
      ":4:12: error: camera.position: expected 3 numbers [x, y, z], found array of 2 values");
  EXPECT_ERROR(
      "[[bird]]\nroute = [[0,0,0],[0,0,1],[0,0,2],[0,0]]\n",
      ":2:34: error: bird[0].route[3]: expected 3 numbers [x, y, z], found array of 2 values");
}

TEST(Scene, SyntaxErrorsHaveThePositionOfTheParser) {
  EXPECT_ERROR(kBird + "[render\n", "scenes/x.toml:3:8: error: syntax: ");
}

TEST(Scene, NonAsciiIsForStringsAndComments) {
  // Allowed where TOML allows it...
  const SceneDesc s = parse_scene("# Möwe über dem Meer\n" + kBird +
                                      "name = \"Möwe\"\n[output]\npattern = '''out/ü/####.png'''\n",
                                  "a.toml");
  EXPECT_EQ(s.bird_names[0], "Möwe");
  EXPECT_EQ(s.output.pattern, "out/ü/####.png");
  // ...and refused before toml++ 3.3 sees it elsewhere (its whitespace test
  // has undefined behaviour for such code points).
  EXPECT_ERROR(kBird + "speed = 1\u0427\n",
               "scenes/x.toml:3:10: error: syntax: non-ASCII character U+0427 outside a string or "
               "comment");
  EXPECT_ERROR(kBird + "name = \"\"\"\\\n\u00a7\"\"\"\n",
               ":4:1: error: syntax: the first character after a line-ending backslash must be "
               "ASCII, found U+00A7");
  EXPECT_ERROR(kBird + "name = \"a\\\u00e9\"\n",
               ":3:11: error: syntax: non-ASCII character U+00E9 after a backslash");
}

// The guard must let every valid TOML construct through: a false alarm would
// reject a good scene that merely has non-ASCII text in a later string.
TEST(Scene, TomlGuardFollowsValidToml) {
  const std::string valid =
      "\xEF\xBB\xBF# BOM, then comments: \u00e9\r\n"
      "a = 1979-05-27 07:32:00\r\n"
      "b = 1979-05-27T07:32:00Z # \u00e9\n"
      "c = {x = 1, y = {z = [1, 2]}, \"\u00e9\" = 'q'}\n"
      "d = [\n  1, # \u00e9\n  2,\n]\n"
      "e = []\nf = {}\ng.\"\u00e9\" . h = \"\"\"\n\u00e9\"\"\"\"\n"
      "  [ t . \"\u00e9\" ] # \u00e9\n"
      "[[u.\"\u00e9\"]]\n"
      "k = [{a = '\u00e9'}, {b = \"\\\"\u00e9\"}]\n"
      "l = +inf\nm = -0.5e3\nn = 0x1F\no = true\np = '''\u00e9'''\n"
      "q = \"\u00e9\"\n";
  EXPECT_FALSE(find_unsafe_toml(valid).has_value()) << find_unsafe_toml(valid)->message;
  EXPECT_NO_THROW((void)toml::parse(valid));
}

TEST(Scene, TomlGuardRejectsNonAsciiWhereTomlxxWouldClassifyIt) {
  for (const std::string bad :
       {"a = 4\"\u00e9\"", "a = 1{\"\u00e9\"}", "a\u00e9 = 1", "a = [1, 2\u00e9]", "[a]\u00e9",
        "a = \"\"\"\\  \u00e9\"\"\"", "a = \"x\"\u00e9"}) {
    EXPECT_TRUE(find_unsafe_toml(bad).has_value()) << bad;
  }
}

TEST(Scene, NanAndInfAreRejected) {
  EXPECT_ERROR(kBird + "speed = nan\n",
               ":3:9: error: bird[0].speed: expected a finite number, found float nan");
  EXPECT_ERROR(kBird + "[sun]\nintensity = -inf\n",
               ":4:13: error: sun.intensity: expected a finite number, found float -inf");
  EXPECT_ERROR("[[bird]]\nroute = [[0,0,0],[0,0,1],[0,inf,2],[0,0,3]]\n",
               ":2:29: error: bird[0].route[2][1]: expected a finite number, found float inf");
}

TEST(Scene, RangesAreChecked) {
  EXPECT_ERROR(kBird + "[render]\nresolution = [0, 540]\n",
               ":4:15: error: render.resolution[0]: expected an integer from 1 to 16384, found 0");
  EXPECT_ERROR(
      kBird + "[render]\nresolution = [960, 20000]\n",
      ":4:20: error: render.resolution[1]: expected an integer from 1 to 16384, found 20000");
  EXPECT_ERROR(kBird + "[render]\nspp = 0\n",
               ":4:7: error: render.spp: expected an integer from 1 to 65536, found 0");
  EXPECT_ERROR(kBird + "[render]\nshutter = 1.5\n",
               ":4:11: error: render.shutter: expected a number from 0 to 1, found 1.5");
  EXPECT_ERROR("[clip]\nfps = -24\n" + kBird,
               ":2:7: error: clip.fps: expected a number from 1 to 1000, found -24");
  EXPECT_ERROR(
      kBird + "[camera]\nfov = 180\n",
      ":4:7: error: camera.fov: expected a number between 0 and 180 (exclusive), found 180");
  EXPECT_ERROR(kBird + "speed = 0\n",
               ":3:9: error: bird[0].speed: expected a number > 0 and <= 1000, found 0");
  EXPECT_ERROR(
      kBird + "[render]\nseed = 4294967296\n",
      ":4:8: error: render.seed: expected an integer from 0 to 4294967295, found 4294967296");
  // toml's int64 extremes must not overflow on the way to int.
  EXPECT_ERROR(kBird + "[render]\nspp = 9223372036854775807\n",
               "render.spp: expected an integer from 1 to 65536, found 9223372036854775807");
  EXPECT_ERROR(kBird + "[render]\ntime_steps = 130\n",
               "render.time_steps: expected an integer from 1 to 129");
}

TEST(Scene, UnknownNamesListTheKnownOnes) {
  EXPECT_ERROR(
      kBird + "species = \"gul\"\n",
      ":3:11: error: bird[0].species: unknown species \"gul\"; did you mean 'gull'? (known: "
      "sparrow, pigeon, gull, albatross, buzzard)");
  EXPECT_ERROR(
      kBird + "model = \"physics\"\n",
      ":3:9: error: bird[0].model: unknown model \"physics\" (known: paper, natural, keyframe)");
  EXPECT_ERROR(kBird + "[camera]\nmode = \"orbitt\"\n",
               ":4:8: error: camera.mode: unknown mode \"orbitt\"; did you mean 'orbit'?");
  EXPECT_ERROR(kBird + "[ground]\nkind = \"grass\"\n",
               "ground.kind: unknown kind \"grass\" (known: plain, checker, none)");
  EXPECT_ERROR(
      kBird + "[render]\nisa = \"avx22\"\n",
      ":4:7: error: render.isa: unknown Embree ISA \"avx22\"; did you mean 'avx2'? (known: "
      "sse2, sse4.2, avx, avx2, avx512, or \"\" for Embree's choice)");
  EXPECT_ERROR(kBird + "[output]\npattern = \"out/f.####.gif\"\n",
               ":4:11: error: output.pattern: unknown image format \".gif\" (known: .exr, .png");
}

TEST(Scene, RoutesAreChecked) {
  EXPECT_ERROR("[[bird]]\nroute = [[0,0,0],[0,0,1],[0,0,2],[0,0,3],[0,0,4]]\n",
               "scenes/x.toml:2:9: error: bird[0].route: needs 4 or 3n+1 points, got 5");
  EXPECT_ERROR("[[bird]]\nwaypoints = [[0,0,0]]\n",
               ":2:13: error: bird[0].waypoints: needs at least 2 waypoints, got 1");
  EXPECT_ERROR("[[bird]]\nroute = [[1,2,3],[1,2,3],[1,2,3],[1,2,3]]\n",
               ":2:9: error: bird[0].route: all points are equal");
  EXPECT_ERROR("[[bird]]\nspeed = 3\n", ":1:1: error: bird[0]: needs a route");
  EXPECT_ERROR(kBird + "waypoints = [[0,0,0],[1,1,1]]\n",
               ":3:13: error: bird[0].waypoints: give either 'route' (Bezier control points) or "
               "'waypoints', not both");
  EXPECT_ERROR("[[bird]]\nwaypoints = [[0,0,0],[1,1,1],[1,1,1]]\n",
               ":2:30: error: bird[0].waypoints[2]: repeats the waypoint before it");
  const SceneDesc w = parse_scene("[[bird]]\nwaypoints = [[0,0,0],[5,0,5],[10,0,0]]\n", "a.toml");
  EXPECT_EQ(w.birds[0].route_kind, motion::RouteKind::Waypoints);
  EXPECT_EQ(w.birds[0].route_points.size(), 3u);
}

TEST(Scene, ASceneNeedsABird) {
  EXPECT_ERROR("", "scenes/x.toml:1:1: error: bird: the scene has no birds");
  EXPECT_ERROR("[render]\nspp = 4\n", ":1:1: error: bird: the scene has no birds");
}

TEST(Scene, CustomBirdNeedsMassSpanAndAspectRatio) {
  EXPECT_ERROR(kBird + "mass = 2\nspan = 1.5\n",
               ":3:8: error: bird[0].mass: a custom bird needs all of mass, span and aspect_ratio; "
               "missing aspect_ratio");
  const SceneDesc s = parse_scene(
      kBird + "species = \"buzzard\"\nmass = 1.1\nspan = 1.4\naspect_ratio = 9\n", "a.toml");
  EXPECT_EQ(s.birds[0].species.group, motion::WingGroup::BroadSlotted);
  EXPECT_EQ(s.birds[0].species.mass_kg, 1.1);
  // Pennycuick for a herring gull's numbers: about 3.6 Hz (spec §11).
  EXPECT_NEAR(s.birds[0].species.wingbeat_hz, motion::pennycuick_frequency(1.1, 1.4, 9), 1e-12);
}

TEST(Scene, AnglesAreDegreesInTheFileAndRadiansInside) {
  const SceneDesc s =
      parse_scene(kBird + "phase = 90\nfrequency = 4\n[camera]\nfov = 60\n", "a.toml");
  EXPECT_NEAR(s.birds[0].phase_offset_rad, std::numbers::pi / 2, 1e-12);
  EXPECT_EQ(s.birds[0].frequency_hz, 4.0);
  EXPECT_NEAR(s.camera.fov_rad, std::numbers::pi / 3, 1e-12);
  EXPECT_NEAR(parse_scene(kBird + "phase = -90\n", "a.toml").birds[0].phase_offset_rad,
              3 * std::numbers::pi / 2, 1e-12);
}

TEST(Scene, InPlaceBirdAnglesAreConvertedOnce) {
  const SceneDesc s = parse_scene(
      "[[bird]]\nposition = [1, 2, 3]\nheading = 180\nfreeze_phase = 90\nmode = \"ascent\"\n",
      "a.toml");
  ASSERT_EQ(s.birds.size(), 1u);
  EXPECT_TRUE(s.birds[0].in_place);
  EXPECT_EQ(s.birds[0].position, glm::dvec3(1, 2, 3));
  EXPECT_NEAR(s.birds[0].heading_rad, std::numbers::pi, 1e-12);
  ASSERT_TRUE(s.birds[0].frozen_phase_rad.has_value());
  EXPECT_NEAR(*s.birds[0].frozen_phase_rad, std::numbers::pi / 2, 1e-12);
  EXPECT_ERROR("[[bird]]\nposition = [0, 0, 0]\nspeed = 3\n",
               ":3:9: error: bird[0].speed: not used by a bird flapping in place");
  EXPECT_ERROR(kBird + "heading = 90\n",
               ":3:11: error: bird[0].heading: only for a bird flapping in place");
}

TEST(Scene, PaperBirdsTakeNoSpeed) {
  EXPECT_ERROR(kBird + "model = \"paper\"\nspeed = 5\n",
               ":4:9: error: bird[0].speed: not used by model \"paper\"");
}

TEST(Scene, BirdNamesAreUnique) {
  EXPECT_ERROR(kBird + "name = \"a\"\n" + kBird + "name = \"a\"\n",
               ":6:8: error: bird[1].name: \"a\" is already the name of bird[0]");
}

TEST(Scene, FixedCameraWithPositionAndLookAt) {
  const SceneDesc s = parse_scene(
      kBird + "[camera]\nposition = [1, 2, 3]\nlook_at = [0, 0, 10]\nup = [0, 2, 0]\n", "a.toml");
  EXPECT_FALSE(s.camera.auto_frame);
  EXPECT_EQ(s.camera.position, glm::dvec3(1, 2, 3));
  EXPECT_EQ(s.camera.up, glm::dvec3(0, 1, 0));
  EXPECT_ERROR(kBird + "[camera]\nposition = [1, 2, 3]\n",
               ":4:12: error: camera.position: give both camera.position and camera.look_at");
  EXPECT_ERROR(kBird + "[camera]\nposition = [0, 5, 0]\nlook_at = [0, 0, 0]\n",
               ":5:11: error: camera.look_at: the view direction is parallel to camera.up");
}

TEST(Scene, CameraKeysOfAnotherModeAreAnError) {
  EXPECT_ERROR(kBird + "[camera]\nradius = 5\n",
               ":4:10: error: camera.radius: only used when camera.mode = \"orbit\"");
}

TEST(Scene, FollowCameraNeedsAnExistingBird) {
  const SceneDesc s =
      parse_scene(kBird + kBird + "[camera]\nmode = \"follow\"\nbird = 1\n", "a.toml");
  EXPECT_EQ(s.camera.mode, CameraDesc::Mode::Follow);
  EXPECT_EQ(s.camera.follow_bird, 1);
  EXPECT_ERROR(kBird + "[camera]\nmode = \"follow\"\nbird = 1\n",
               ":5:8: error: camera.bird: no bird 1; the scene has 1 (0 to 0)");
}

// Issue 19: a bird flapping in place has no route; the orbit's default
// centre is where it stands (it was the origin, at ground level).
TEST(Scene, OrbitCameraCentresOnBirdsInPlace) {
  const SceneDesc s = parse_scene(
      "[[bird]]\nposition = [0, 1.5, 0]\n[camera]\nmode = \"orbit\"\nradius = 3.5\n", "t.toml");
  EXPECT_EQ(s.camera.orbit_center, glm::dvec3(0, 1.5, 0));
  const SceneDesc two = parse_scene(kBird +
                                        "[[bird]]\nposition = [4, 2, 40]\n[camera]\n"
                                        "mode = \"orbit\"\nradius = 3.5\n",
                                    "t.toml");
  EXPECT_EQ(two.camera.orbit_center, glm::dvec3(2, 1, 20));  // route [0,0,0..30] and [4,2,40]
}

// Issue 19: a paper bird (5 s whatever the route) set against a natural one
// made the natural bird run off its route for the rest of the clip; the
// natural bird's flight decides.
TEST(Scene, NaturalBirdsDecideTheDerivedDuration) {
  const std::string natural =
      "[[bird]]\nmodel = \"natural\"\nspeed = 10\nroute = [[0,0,0],[0,0,10],[0,0,20],[0,0,35]]\n";
  const std::string paper =
      "[[bird]]\nmodel = \"paper\"\nroute = [[0,0,0],[0,0,10],[0,0,20],[0,0,35]]\n";
  const SceneDesc s = parse_scene(paper + natural, "p.toml");
  EXPECT_TRUE(s.duration_derived);
  EXPECT_EQ(s.clip.frame_count, 84);  // 35 m at 10 m/s = 3.5 s at 24 fps
  const SceneDesc in_place = parse_scene("[[bird]]\nposition = [0, 1, 0]\n" + natural, "q.toml");
  EXPECT_EQ(in_place.clip.frame_count, 84);
  EXPECT_EQ(parse_scene(paper, "r.toml").clip.frame_count, 120);  // paper alone: 5 s
}

TEST(Scene, OrbitCameraCentresOnTheRoutes) {
  const SceneDesc s =
      parse_scene(kBird + "[camera]\nmode = \"orbit\"\nradius = 20\nstart = 90\n", "a.toml");
  EXPECT_EQ(s.camera.orbit_center, glm::dvec3(0, 0, 15));
  EXPECT_EQ(s.camera.orbit_radius, 20);
  EXPECT_NEAR(s.camera.orbit_start_rad, std::numbers::pi / 2, 1e-12);
  EXPECT_ERROR(kBird + "[camera]\nmode = \"orbit\"\n",
               ":3:1: error: camera: mode \"orbit\" needs 'radius'");
}

TEST(Scene, OutputFormatFollowsTheExtension) {
  const SceneDesc exr = parse_scene(kBird + "[output]\npattern = \"o/f.###.EXR\"\n", "a.toml");
  EXPECT_EQ(exr.output.format, OutputDesc::Format::Exr);
  EXPECT_EQ(exr.output.pattern_pos.line, 4u);
  EXPECT_EQ(exr.output.pattern_pos.column, 11u);
  const SceneDesc jpg = parse_scene(kBird + "[output]\npattern = \"o/f.###.jpg\"\n", "a.toml");
  EXPECT_EQ(jpg.output.format, OutputDesc::Format::Jpeg);
  EXPECT_FALSE(jpg.output.alpha);
  EXPECT_ERROR(kBird + "[output]\npattern = \"o/f.###.jpg\"\nalpha = true\n",
               ":5:9: error: output.alpha: JPEG has no alpha channel");
  EXPECT_ERROR(kBird + "[output]\npattern = \"o/f.png\"\n",
               ":4:11: error: output.pattern: needs a run of '#' for the frame number");
  EXPECT_ERROR(kBird + "[output]\npattern = \"o/##/f.##.png\"\n", "needs exactly one run of '#'");
}

TEST(Scene, ResolutionKeepsItsPosition) {
  const SceneDesc s = parse_scene(kBird + "[render]\nresolution = [64, 32]\n", "a.toml");
  EXPECT_EQ(s.render.width, 64);
  EXPECT_EQ(s.render.height, 32);
  EXPECT_EQ(s.render.resolution_pos.line, 4u);
  EXPECT_EQ(s.render.resolution_pos.column, 14u);
}

TEST(Scene, LaterErrorsCanPointIntoTheFile) {
  const SceneDesc s = parse_scene("[clip]\nframes = 10\n" + kBird, "scenes/c.toml");
  EXPECT_STREQ(
      scene_error(s, s.clip_pos, "clip", "--frames 1-20 is outside the clip's 1-10").what(),
      "scenes/c.toml:2:10: error: clip: --frames 1-20 is outside the clip's 1-10");
}

TEST(Scene, MessagesAreOneLine) {
  const std::string m = error_of(kBird + "\"a\\nb\" = 1\n");
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  EXPECT_NE(m.find("bird[0].\"a\\nb\": unknown key"), std::string::npos) << m;
}

const std::string kFlock =
    "[flock]\ncount = 12\nspecies = {gull = 0.7, pigeon = 0.3}\nbehaviour = \"offset\"\n"
    "route = [[0,0,0],[0,0,10],[0,0,20],[0,0,30]]\nspread = [3, 1, 3]\n";

TEST(Scene, FlockExpandsToCountBirdsWithVariedPhases) {
  const SceneDesc s = parse_scene(kBird + kFlock, "a.toml");
  ASSERT_EQ(s.birds.size(), 13u);
  ASSERT_EQ(s.bird_names.size(), 13u);
  ASSERT_EQ(s.bird_pos.size(), 13u);
  EXPECT_EQ(s.bird_names[1], "flock0");
  EXPECT_EQ(s.bird_names[12], "flock11");
  std::set<double> phases;
  std::set<std::string> species;
  for (std::size_t i = 1; i < s.birds.size(); ++i) {
    const auto& b = s.birds[i];
    phases.insert(b.phase_offset_rad);
    species.insert(b.species.name);
    EXPECT_GE(b.phase_offset_rad, 0);
    EXPECT_LT(b.phase_offset_rad, 2 * std::numbers::pi);
    // Offsets stay within the spread; the route keeps its shape.
    const glm::dvec3 offset = b.route_points[0];
    EXPECT_LE(std::abs(offset.x), 3);
    EXPECT_LE(std::abs(offset.y), 1);
    EXPECT_LE(std::abs(offset.z), 3);
    EXPECT_NEAR(b.route_points[3].z - offset.z, 30, 1e-12);
    EXPECT_EQ(b.route_points[3].x, offset.x);
    // Jitter of ±10 % around the species' cruise speed and wing-beat frequency.
    EXPECT_NEAR(b.speed_mps, b.species.cruise_mps, 0.1 * b.species.cruise_mps + 1e-12);
    ASSERT_TRUE(b.frequency_hz.has_value());
    EXPECT_NEAR(*b.frequency_hz, b.species.wingbeat_hz, 0.1 * b.species.wingbeat_hz + 1e-12);
    EXPECT_EQ(s.bird_pos[i].line, 3u);
  }
  EXPECT_EQ(phases.size(), 12u);
  EXPECT_EQ(species.size(), 2u);
}

bool same_birds(const SceneDesc& a, const SceneDesc& b) {
  if (a.birds.size() != b.birds.size()) return false;
  for (std::size_t i = 0; i < a.birds.size(); ++i) {
    const auto &x = a.birds[i], &y = b.birds[i];
    if (x.species.name != y.species.name || x.route_points != y.route_points ||
        x.phase_offset_rad != y.phase_offset_rad || x.speed_mps != y.speed_mps ||
        x.frequency_hz != y.frequency_hz) {
      return false;
    }
  }
  return true;
}

TEST(Scene, FlockExpansionIsDeterministic) {
  const SceneDesc a = parse_scene(kFlock + "seed = 7\n", "a.toml");
  const SceneDesc b = parse_scene(kFlock + "seed = 7\n", "b.toml");
  const SceneDesc c = parse_scene(kFlock + "seed = 8\n", "a.toml");
  EXPECT_TRUE(same_birds(a, b));
  EXPECT_FALSE(same_birds(a, c));
  // Pinned values: the expansion must not change between builds or
  // standard libraries (it uses its own hash, not std:: distributions).
  const SceneDesc d = parse_scene(kFlock, "a.toml");
  EXPECT_NEAR(d.birds[0].phase_offset_rad, kPinnedPhase0, 1e-15);
}

TEST(Scene, FlockSpeciesMixFollowsTheWeights) {
  const SceneDesc s = parse_scene(
      "[flock]\ncount = 2000\nspecies = {gull = 3, sparrow = 1}\nbehaviour = \"offset\"\n"
      "waypoints = [[0,0,0],[10,0,0]]\nspeed_jitter = 0\nfrequency_jitter = 0\n",
      "a.toml");
  const auto sparrows = std::count_if(s.birds.begin(), s.birds.end(),
                                      [](const auto& b) { return b.species.name == "sparrow"; });
  EXPECT_NEAR(static_cast<double>(sparrows) / 2000, 0.25, 0.04);
  EXPECT_EQ(s.birds[0].speed_mps, s.birds[0].species.cruise_mps);
  EXPECT_FALSE(s.birds[0].frequency_hz.has_value());
}

TEST(Scene, AFlockTooDenseForItsSpreadIsAnErrorNamingTheNumbers) {
  EXPECT_ERROR("[flock]\ncount = 200\nspread = [2, 1, 2]\nwaypoints = [[0,0,0],[10,0,0]]\n",
               ":3:10: error: flock.spread: too dense: 200 birds kept 1.75 m apart (min_spacing 1 "
               "spans, with a 1.25 margin) need about 1072 m³ but spread [2, 1, 2] holds 124 m³");
  // The same flock fits at a third of the spacing.
  EXPECT_NO_THROW(
      parse_scene("[flock]\ncount = 20\nspread = [2, 1, 2]\nmin_spacing = 0.3\nwaypoints = "
                  "[[0,0,0],[10,0,0]]\n",
                  "a.toml"));
}

TEST(Scene, FlockBehaviourKeysAreChecked) {
  EXPECT_ERROR(
      "[flock]\ncount = 3\nmodel = \"paper\"\nbehaviour = \"flock\"\n"
      "waypoints = [[0,0,0],[10,0,0]]\n",
      ":4:13: error: flock.behaviour: model \"paper\" flies its route in uniform t");
  EXPECT_ERROR(
      "[flock]\ncount = 3\nbehaviour = \"offset\"\nneighbours = 5\n"
      "waypoints = [[0,0,0],[10,0,0]]\n",
      ":4:14: error: flock.neighbours: only for behaviour = \"flock\"");
  EXPECT_ERROR("[flock]\ncount = 3\nbehaviour = \"boids\"\nwaypoints = [[0,0,0],[10,0,0]]\n",
               ":3:13: error: flock.behaviour:");
  EXPECT_ERROR(
      "[flock]\ncount = 3\nformation = \"v\"\nspread = [1, 1, 1]\n"
      "waypoints = [[0,0,0],[10,0,0]]\n",
      ":4:10: error: flock.spread: a V formation places its birds itself");
  EXPECT_ERROR(
      "[flock]\ncount = 3\nspecies = \"sparrow\"\nspeed = 30\n"
      "waypoints = [[0,0,0],[10,0,0]]\n",
      ":4:9: error: flock.speed: a sparrow flies 5 to 15 m/s");
}

TEST(Scene, AVFormationKeepsItsRanksApartAlongTheDiagonal) {
  const SceneDesc s = parse_scene(
      "[clip]\nduration = 2\n[flock]\ncount = 9\nformation = \"v\"\nspeed_jitter = 0\n"
      "waypoints = [[0,10,0],[0,10,60]]\n",
      "a.toml");
  ASSERT_EQ(s.birds.size(), 9u);
  // Bird 0 leads; birds 1 and 2 fly one rank back, to its left and right.
  const glm::dvec3 apex = s.birds[0].route_points[0];
  const glm::dvec3 left = s.birds[1].route_points[0], right = s.birds[2].route_points[0];
  EXPECT_LT(left.z, apex.z - 0.5);
  EXPECT_GT(left.x, apex.x + 1.0);  // +X is the left of a bird flying +Z
  EXPECT_LT(right.x, apex.x - 1.0);
  // Gulls 1.4 m span: neighbours along the diagonal at least 1.25 spans apart.
  EXPECT_GE(glm::length(left - apex), 1.25 * 1.4);
}

TEST(Scene, FlockIsChecked) {
  EXPECT_ERROR("[flock]\ncount = 0\nwaypoints = [[0,0,0],[1,0,0]]\n",
               ":2:9: error: flock.count: expected an integer from 1 to 100000, found 0");
  EXPECT_ERROR("[flock]\nwaypoints = [[0,0,0],[1,0,0]]\n", ":1:1: error: flock: needs 'count'");
  EXPECT_ERROR(
      "[flock]\ncount = 3\nspecies = {gull = 1, dodo = 1}\nwaypoints = [[0,0,0],[1,0,0]]\n",
      ":3:22: error: flock.species.dodo: unknown species \"dodo\"");
  EXPECT_ERROR("[flock]\ncount = 3\nspecies = {gull = 0}\nwaypoints = [[0,0,0],[1,0,0]]\n",
               ":3:19: error: flock.species.gull: expected a number > 0");
  EXPECT_ERROR(kBird + "name = \"flock1\"\n[flock]\ncount = 3\nwaypoints = [[0,0,0],[1,0,0]]\n",
               ":4:1: error: flock.name: flock bird \"flock1\" would have the name of bird[0]");
}

TEST(Scene, FileProblemsNameTheFileWithoutAPosition) {
  const fs::path dir = temp_dir();
  const std::string missing = (dir / "missing.toml").string();
  const fs::path big = write_file("big.toml", std::string(kMaxSceneBytes + 1, '#'));
  const fs::path nul = write_file("nul.toml", kBird + std::string("\0x", 2));
  const std::pair<std::string, std::string> cases[] = {
      {missing, "no such file"},
      {dir.string(), "is a directory, not a scene file"},
      {big.string(), "larger than 4 MiB (4194305 bytes); not a scene"},
      {nul.string(), "not a text file: contains a NUL byte at offset 54 (line 3)"},
  };
  for (const auto& [path, message] : cases) {
    try {
      load_scene(path);
      ADD_FAILURE() << path << " loaded";
    } catch (const SceneError& e) {
      EXPECT_EQ(std::string(e.what()), path + ": error: " + message);
    }
  }
}

TEST(Scene, LoadsAGoodFile) {
  const fs::path good = write_file("good.toml", kBird);
  const SceneDesc s = load_scene(good.string());
  EXPECT_EQ(s.name, "good");
  EXPECT_EQ(s.birds.size(), 1u);
}

TEST(Scene, SuggestionsAreForTyposOnly) {
  EXPECT_ERROR(kBird + "[render]\nSPP = 4\n", "render.SPP: unknown key; did you mean 'spp'?");
  EXPECT_ERROR(kBird + "[render]\nsamples = 4\n", "render.samples: unknown key (known:");
  EXPECT_ERROR(kBird + "[camera]\nfvo = 4\n", "camera.fvo: unknown key; did you mean 'fov'?");
}

// docs/scene-format.md's example must stay a valid scene with the values it states.
TEST(Scene, DocumentedExampleLoads) {
  std::ifstream in(fs::path(WINGBEAT_SOURCE_DIR) / "docs" / "scene-format.md");
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto begin = doc.find("```toml\n");
  ASSERT_NE(begin, std::string::npos);
  const auto end = doc.find("```", begin + 8);
  ASSERT_NE(end, std::string::npos);
  const SceneDesc s = parse_scene(doc.substr(begin + 8, end - begin - 8), "docs/example.toml");
  EXPECT_EQ(s.name, "crossing");
  EXPECT_EQ(s.clip.frame_count, 144);
  ASSERT_EQ(s.birds.size(), 10u);
  EXPECT_EQ(s.bird_names[1], "big-buzzard");
  EXPECT_EQ(s.bird_names[9], "flock7");
  EXPECT_NE(s.birds[1].species.wingbeat_hz, motion::find_species("buzzard")->wingbeat_hz);
  EXPECT_FALSE(s.camera.auto_frame);
  EXPECT_EQ(s.output.pattern, "out/crossing/frame.####.png");
}

// Each tests/bad_scenes/NN_kind.toml starts with `# expect: <fragment>`; the
// fragment must be in the message load_scene throws.
TEST(Scene, BadScenesFailWithTheirExpectedMessage) {
  const fs::path dir = fs::path(WINGBEAT_SOURCE_DIR) / "tests" / "bad_scenes";
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".toml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  EXPECT_GE(files.size(), 30u);
  for (const auto& file : files) {
    std::ifstream in(file, std::ios::binary);
    std::string first;
    std::getline(in, first);
    const std::string prefix = "# expect: ";
    ASSERT_EQ(first.rfind(prefix, 0), 0u) << file << " lacks its '# expect: ' line";
    const std::string expected = first.substr(prefix.size());
    std::string message;
    try {
      load_scene(file.string());
    } catch (const SceneError& e) {
      message = e.what();
    }
    EXPECT_NE(message, "") << file << " loaded without error";
    EXPECT_NE(message.find(expected), std::string::npos)
        << file << "\nmessage: " << message << "\nwanted:  " << expected;
    EXPECT_EQ(message.find('\n'), std::string::npos) << file;
  }
}

}  // namespace
}  // namespace wingbeat::scene
