// BVH loader: synthetic files with exact expected values (channel orders, End Sites, line
// endings, names with spaces, units, edge cases that must parse) and every real file in the
// shared mocap folder against the values documented in shared/mocap/SOURCES.md.
#include "io/bvh.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "anim/forward_kinematics.h"
#include "base/input_error.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Two joints and an End Site; 6 + 3 channels; 2 frames.
const char* const kSmall =
    "HIERARCHY\n"
    "ROOT Hips\n"
    "{\n"
    "\tOFFSET 1 2 3\n"
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "\tJOINT Left Hip\n"
    "\t{\n"
    "\t\tOFFSET 10 -20.5 0.25\n"
    "\t\tCHANNELS 3 Xrotation Yrotation Zrotation\n"
    "\t\tEnd Site\n"
    "\t\t{\n"
    "\t\t\tOFFSET 0 -5 0\n"
    "\t\t}\n"
    "\t}\n"
    "}\n"
    "MOTION\n"
    "Frames: 2\n"
    "Frame Time: 0.5\n"
    "1 2 3 4 5 6 7 8 9\n"
    "-1 -2 -3 -4 -5 -6 -7 -8 -9.5\n";

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
    s.replace(p, from.size(), to);
  return s;
}

// Message of the InputError thrown by parse_bvh, or "" when it parses.
std::string parse_error(const std::string& text) {
  try {
    parse_bvh(text, "t.bvh");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A file whose only joint has the given CHANNELS list (file units: metres) and one frame.
std::string one_joint(const std::string& channels, const std::string& values,
                      const std::string& offset = "0 0 0") {
  const int count = channels.empty()
                        ? 0
                        : 1 + static_cast<int>(std::count(channels.begin(), channels.end(), ' '));
  return "HIERARCHY\nROOT r\n{\nOFFSET " + offset + "\nCHANNELS " + std::to_string(count) + " " +
         channels + "\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n" + values + "\n";
}

glm::dvec3 rotate_axis(char axis, double degrees, glm::dvec3 v) {
  const double a = degrees * kPi / 180.0, c = std::cos(a), s = std::sin(a);
  switch (axis) {
    case 'X':
      return {v.x, c * v.y - s * v.z, s * v.y + c * v.z};
    case 'Y':
      return {c * v.x + s * v.z, v.y, -s * v.x + c * v.z};
    default:
      return {c * v.x - s * v.y, s * v.x + c * v.y, v.z};
  }
}

void expect_near(glm::vec3 a, glm::dvec3 b, double tol, const std::string& what = "") {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(a.z, b.z, tol) << what;
}

TEST(Bvh, ParsesHierarchyAndMotionExactly) {
  const BvhClip clip = parse_bvh(kSmall, "small.bvh", LengthUnit::Centimetres);
  EXPECT_EQ(clip.source, "small.bvh");
  ASSERT_EQ(clip.joints.size(), 3u);
  EXPECT_EQ(clip.joints[0].name, "Hips");
  EXPECT_EQ(clip.joints[1].name, "Left Hip");
  EXPECT_EQ(clip.joints[2].name, "Left Hip_end");
  EXPECT_EQ(clip.joints[0].parent, -1);
  EXPECT_EQ(clip.joints[1].parent, 0);
  EXPECT_EQ(clip.joints[2].parent, 1);
  EXPECT_EQ(clip.joints[0].offset, glm::dvec3(1, 2, 3));
  EXPECT_EQ(clip.joints[1].offset, glm::dvec3(10, -20.5, 0.25));
  EXPECT_EQ(clip.joints[2].offset, glm::dvec3(0, -5, 0));
  EXPECT_FALSE(clip.joints[0].end_site);
  EXPECT_TRUE(clip.joints[2].end_site);
  using C = BvhChannel;
  EXPECT_EQ(clip.joints[0].channels, (std::vector<C>{C::Xposition, C::Yposition, C::Zposition,
                                                     C::Zrotation, C::Xrotation, C::Yrotation}));
  EXPECT_EQ(clip.joints[1].channels, (std::vector<C>{C::Xrotation, C::Yrotation, C::Zrotation}));
  EXPECT_TRUE(clip.joints[2].channels.empty());
  EXPECT_EQ(clip.joints[0].first_channel, 0);
  EXPECT_EQ(clip.joints[1].first_channel, 6);
  EXPECT_EQ(clip.channel_count, 9);
  EXPECT_EQ(clip.frame_count, 2);
  EXPECT_EQ(clip.frame_time, 0.5);
  EXPECT_EQ(clip.metres_per_unit, 0.01);
  ASSERT_EQ(clip.motion.size(), 18u);
  EXPECT_EQ(clip.value(0, 0), 1.0f);
  EXPECT_EQ(clip.value(0, 8), 9.0f);
  EXPECT_EQ(clip.value(1, 0), -1.0f);
  EXPECT_EQ(clip.value(1, 8), -9.5f);
}

TEST(Bvh, LineEndingsAndTabsDoNotMatter) {
  const BvhClip lf = parse_bvh(kSmall, "lf.bvh");
  const std::string variants[] = {
      replace_all(kSmall, "\n", "\r\n"),                                           // CRLF
      replace_all(kSmall, "\n", "\r"),                                             // old Mac CR
      replace_all(replace_all(kSmall, "\n", "\r\n"), "\r\n\tJOINT", "\n\tJOINT"),  // mixed
      replace_all(replace_all(kSmall, "\t", " \t  "), "0 ", "0\t\t"),  // tabs everywhere
      replace_all(kSmall, "\n1 2", "\n\n\n   1 2"),                    // blank lines
      std::string(kSmall) + "\n\r\n  \t\n",                            // trailing whitespace
  };
  for (size_t v = 0; v < std::size(variants); ++v) {
    SCOPED_TRACE("variant " + std::to_string(v));
    const BvhClip c = parse_bvh(variants[v], "v.bvh");
    ASSERT_EQ(c.joints.size(), lf.joints.size());
    for (size_t i = 0; i < c.joints.size(); ++i) {
      EXPECT_EQ(c.joints[i].name, lf.joints[i].name);
      EXPECT_EQ(c.joints[i].offset, lf.joints[i].offset);
      EXPECT_EQ(c.joints[i].channels, lf.joints[i].channels);
    }
    EXPECT_EQ(c.motion, lf.motion);
    EXPECT_EQ(c.frame_time, lf.frame_time);
  }
  // Line numbers in messages count CRLF and lone CR as one line break each.
  const std::string bad =
      replace_all(kSmall, "Xrotation Yrotation Zrotation", "Xrotation Qrotation Zrotation");
  EXPECT_EQ(parse_error(bad).substr(0, 8), "t.bvh:9:");
  EXPECT_EQ(parse_error(replace_all(bad, "\n", "\r\n")).substr(0, 8), "t.bvh:9:");
  EXPECT_EQ(parse_error(replace_all(bad, "\n", "\r")).substr(0, 8), "t.bvh:9:");
}

TEST(Bvh, JointNamesAreTheRestOfTheLineTrimmed) {
  std::string text = replace_all(kSmall, "ROOT Hips\n{", "ROOT   Hips of  the rig \t {");
  text = replace_all(text, "JOINT Left Hip\n", "JOINT \t Left Hip (1)  \r\n");
  const BvhClip clip = parse_bvh(text, "names.bvh");
  EXPECT_EQ(clip.joints[0].name, "Hips of  the rig");
  EXPECT_EQ(clip.joints[1].name, "Left Hip (1)");
  EXPECT_EQ(clip.joints[2].name, "Left Hip (1)_end");
}

TEST(Bvh, EndSitesAreNamedAfterTheirParent) {
  const std::string text =
      "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 0\n"
      "End Site\n{\nOFFSET 0 1 0\n}\n"
      "End Site\n{\nOFFSET 0 2 0\n}\n"
      "JOINT b\n{\nOFFSET 1 0 0\nCHANNELS 1 Yrotation\n}\n"
      "}\nMOTION\nFrames: 1\nFrame Time: 1\n7\n";
  const BvhClip clip = parse_bvh(text, "ends.bvh");
  ASSERT_EQ(clip.joints.size(), 4u);
  EXPECT_EQ(clip.joints[1].name, "a_end");
  EXPECT_EQ(clip.joints[2].name, "a_end2");
  EXPECT_EQ(clip.joints[3].name, "b");
  EXPECT_EQ(clip.joints[3].parent, 0);  // a joint without children is fine
  EXPECT_EQ(clip.joints[3].first_channel, 0);
  EXPECT_EQ(clip.channel_count, 1);
  const Skeleton s = skeleton_from_bvh(clip);
  EXPECT_EQ(s.is_end_site, (std::vector<uint8_t>{0, 1, 1, 0}));
  EXPECT_NO_THROW(s.validate());
}

TEST(Bvh, AnyChannelCountFromZeroToSix) {
  const std::string text =
      "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 1 Yposition\n"
      "JOINT a\n{\nOFFSET 0 0 0\nCHANNELS 0\n"
      "JOINT b\n{\nOFFSET 0 0 0\nCHANNELS 2 Zrotation Xposition\n"
      "JOINT c\n{\nOFFSET 0 0 0\nCHANNELS 4 Yrotation Zposition Xrotation Zrotation\n"
      "JOINT d\n{\nOFFSET 0 0 0\nCHANNELS 5 Xrotation Yrotation Zrotation Xposition Yposition\n"
      "}}}}}\nMOTION\nFrames: 1\nFrame Time: 1\n1 2 3 4 5 6 7 8 9 10 11 12\n";
  const BvhClip clip = parse_bvh(text, "counts.bvh");
  ASSERT_EQ(clip.joints.size(), 5u);
  const int first[] = {0, 1, 1, 3, 7};
  const size_t count[] = {1, 0, 2, 4, 5};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(clip.joints[i].first_channel, first[i]) << i;
    EXPECT_EQ(clip.joints[i].channels.size(), count[i]) << i;
    EXPECT_EQ(clip.joints[i].parent, i - 1);
  }
  EXPECT_EQ(clip.channel_count, 12);
  EXPECT_EQ(clip.value(0, 7), 8.0f);
}

TEST(Bvh, GoodEdgeCasesParse) {
  // Each must parse; first_value is the first MOTION value it must yield.
  struct Case {
    const char* what;
    std::string text;
    float first_value;
  };
  const std::string base = one_joint("Xposition Yrotation", "1.5 2");
  const Case cases[] = {
      {"UTF-8 byte order mark", "\xEF\xBB\xBF" + base, 1.5f},
      {"no final newline", base.substr(0, base.size() - 1), 1.5f},
      {"values glued to labels",
       replace_all(replace_all(base, "Frames: 1", "Frames:1"), "Time: 0.1", "Time:0.1"), 1.5f},
      {"leading dot, plus sign, exponent", one_joint("Xposition Yrotation", "+.5 -2.5e+1"), 0.5f},
      {"blank lines and tabs around a row", one_joint("Xposition Yrotation", "\n\n\t7  8\t\n\n"), 7.0f},
      {"underflow reads as zero", one_joint("Xposition Yrotation", "1e-400 0"), 0.0f},
      {"lower-case keywords",
       replace_all(replace_all(base, "OFFSET", "offset"), "Xposition", "xPOSITION"), 1.5f},
      {"braces on the name line and glued",
       replace_all(replace_all(base, "ROOT r\n{", "ROOT r {"), "\n}\n", "}\n"), 1.5f},
      {"OFFSET and CHANNELS swapped",
       replace_all(base, "OFFSET 0 0 0\nCHANNELS 2 Xposition Yrotation",
                   "CHANNELS 2 Xposition Yrotation\nOFFSET 0 0 0"),
       1.5f},
      {"integer-looking floats", one_joint("Xposition Yrotation", "3 -0", "1 2 3"), 3.0f},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    BvhClip clip;
    ASSERT_NO_THROW(clip = parse_bvh(c.text, "edge.bvh")) << parse_error(c.text);
    ASSERT_EQ(clip.motion.size(), 2u);
    EXPECT_EQ(clip.value(0, 0), c.first_value);
  }
  EXPECT_EQ(parse_bvh(cases[3].text, "e.bvh").value(0, 1), -25.0f);
  EXPECT_EQ(parse_bvh(one_joint("", ""), "e.bvh").channel_count, 0);  // no channels at all
}

TEST(Bvh, ErrorsNameSourceAndLine) {
  EXPECT_EQ(parse_error(replace_all(kSmall, "OFFSET 10 -20.5 0.25", "OFFSET 10 -20.5 x")),
            "t.bvh:8: invalid number 'x' in OFFSET of joint 'Left Hip'");
  EXPECT_EQ(parse_error(replace_all(kSmall, "-9.5", "")),
            "t.bvh:20: MOTION truncated: expected 2 frames x 9 channels = 18 values, got 17 "
            "(frame 1 is incomplete)");
  EXPECT_EQ(parse_error(std::string(kSmall) + "\n\n0\n"),
            "t.bvh:23: extra values after the declared 2 frames: '0'");
  EXPECT_EQ(parse_error(replace_all(kSmall, "JOINT Left Hip", "JOINT Hips")),
            "t.bvh:6: duplicate joint name 'Hips'");
  // Garbage is quoted safely and shortened.
  EXPECT_EQ(parse_error(std::string("\x01\xff") + std::string(100, 'a')),
            "t.bvh:1: expected HIERARCHY, got '\\x01\\xFF" + std::string(38, 'a') + "...'");
}

TEST(Bvh, DeepButAllowedNestingParses) {
  std::string text = "HIERARCHY\nROOT j0\n{\nOFFSET 0 1 0\nCHANNELS 0\n";
  for (int i = 1; i < 256; ++i)
    text += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 1 0\nCHANNELS 0\n";
  text += std::string(256, '}') + "\nMOTION\nFrames: 1\nFrame Time: 1\n";
  const BvhClip clip = parse_bvh(text, "deep.bvh");
  EXPECT_EQ(clip.joints.size(), 256u);
  EXPECT_EQ(clip.metres_per_unit, 0.01);  // 255 units tall -> centimetres
}

TEST(Bvh, UnitsFromRestHeight) {
  EXPECT_EQ(metres_per_unit(LengthUnit::Metres), 1.0);
  EXPECT_EQ(metres_per_unit(LengthUnit::Centimetres), 0.01);
  EXPECT_NEAR(metres_per_unit(LengthUnit::CmuUnits), 0.056444, 1e-6);
  EXPECT_EQ(metres_per_unit(LengthUnit::Auto), 0.0);
  // Root at 0, one child up by `up` and an End Site down by `down`: height = up + down.
  auto clip_of_height = [](double up, double down, LengthUnit unit = LengthUnit::Auto) {
    const std::string text =
        "HIERARCHY\nROOT r\n{\nOFFSET 5 500 5\nCHANNELS 0\nJOINT head\n{\nOFFSET 0 " +
        std::to_string(up) + " 0\nCHANNELS 0\n}\nEnd Site\n{\nOFFSET 0 " + std::to_string(-down) +
        " 0\n}\n}\nMOTION\nFrames: 1\nFrame Time: 1\n";
    return parse_bvh(text, "u.bvh", unit);
  };
  EXPECT_EQ(clip_of_height(0.8, 0.9).metres_per_unit, 1.0);               // 1.7 m person
  EXPECT_EQ(clip_of_height(2.0, 1.99).metres_per_unit, 1.0);              // 3.99: still metres
  EXPECT_NEAR(clip_of_height(2.0, 2.0).metres_per_unit, 0.056444, 1e-6);  // 4.0: CMU
  EXPECT_NEAR(clip_of_height(10, 14).metres_per_unit, 0.056444, 1e-6);    // cgspeed-like, 24
  EXPECT_NEAR(clip_of_height(40, 39.99).metres_per_unit, 0.056444, 1e-6);
  EXPECT_EQ(clip_of_height(40, 40).metres_per_unit, 0.01);  // 80: centimetres
  EXPECT_EQ(clip_of_height(80, 90).metres_per_unit, 0.01);
  // An explicit unit wins over the height.
  EXPECT_EQ(clip_of_height(80, 90, LengthUnit::Metres).metres_per_unit, 1.0);
  EXPECT_NEAR(clip_of_height(0.8, 0.9, LengthUnit::CmuUnits).metres_per_unit, 0.056444, 1e-6);
  // The skeleton is in metres.
  const Skeleton s = skeleton_from_bvh(clip_of_height(80, 90));
  EXPECT_EQ(s.names, (std::vector<std::string>{"r", "head", "r_end"}));
  expect_near(s.offsets[0], {0.05, 5.0, 0.05}, 1e-6);
  expect_near(s.offsets[1], {0.0, 0.8, 0.0}, 1e-6);
  expect_near(s.offsets[2], {0.0, -0.9, 0.0}, 1e-6);
}

TEST(Bvh, FramePosePositionChannelsReplaceTheOffsetInMetres) {
  const BvhClip clip = parse_bvh(kSmall, "small.bvh", LengthUnit::Centimetres);
  std::vector<glm::quat> r(3);
  std::vector<glm::vec3> t(3);
  bvh_frame_pose(clip, 0, r, t);
  expect_near(t[0], {0.01 * 1, 0.01 * 2, 0.01 * 3}, 1e-7);  // channels (1 2 3), not OFFSET + channels
  expect_near(t[1], {0.10, -0.205, 0.0025}, 1e-7);  // no position channels: the offset
  expect_near(t[2], {0.0, -0.05, 0.0}, 1e-7);
  EXPECT_EQ(r[2], glm::quat(1, 0, 0, 0));  // End Site: identity
  bvh_frame_pose(clip, 1, r, t);
  expect_near(t[0], {-0.01, -0.02, -0.03}, 1e-7);
  // Position channels on a non-root joint replace its offset too, in any order in the list, and
  // only on the axes they name.
  const std::string text =
      "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 0\nJOINT a\n{\nOFFSET 100 200 300\n"
      "CHANNELS 3 Zposition Yrotation Xposition\n}\n}\nMOTION\nFrames: 1\nFrame Time: 1\n"
      "3 90 1\n";
  const BvhClip c = parse_bvh(text, "p.bvh", LengthUnit::Centimetres);
  std::vector<glm::quat> r2(2);
  std::vector<glm::vec3> t2(2);
  bvh_frame_pose(c, 0, r2, t2);
  expect_near(t2[1], {0.01, 2.00, 0.03}, 1e-6);
  expect_near(r2[1] * glm::vec3(1, 0, 0), {0, 0, -1}, 1e-6);
}

TEST(Bvh, RotationComposesInFileChannelOrder) {
  // Zrotation 90 then Xrotation 90: R = Rz * Rx, so x -> Rx -> x -> Rz -> y.
  const BvhClip zx = parse_bvh(one_joint("Zrotation Xrotation", "90 90"), "zx.bvh");
  const BvhClip xz = parse_bvh(one_joint("Xrotation Zrotation", "90 90"), "xz.bvh");
  glm::quat r[1];
  glm::vec3 t[1];
  bvh_frame_pose(zx, 0, r, t);
  expect_near(r[0] * glm::vec3(1, 0, 0), {0, 1, 0}, 1e-6, "Rz*Rx");
  bvh_frame_pose(xz, 0, r, t);
  expect_near(r[0] * glm::vec3(1, 0, 0), {0, 0, 1}, 1e-6, "Rx*Rz");

  // All six orders of a generic three-axis rotation equal the hand-composed product.
  const double angles[3] = {31.0, -47.0, 118.0};
  const char* const orders[] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};
  const glm::dvec3 probes[] = {{1, 0, 0}, {0, 1, 0}, {0.3, -0.5, 0.8}};
  std::set<std::string> distinct;
  for (const char* order : orders) {
    SCOPED_TRACE(order);
    std::string channels, values;
    for (int k = 0; k < 3; ++k) {
      channels += std::string(k ? " " : "") + order[k] + "rotation";
      values += std::to_string(angles[k]) + " ";
    }
    const BvhClip clip = parse_bvh(one_joint(channels, values), "o.bvh");
    bvh_frame_pose(clip, 0, r, t);
    // Quaternion composed by hand: q = q(a0) * q(a1) * q(a2).
    glm::dquat q(1, 0, 0, 0);
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 axis(order[k] == 'X', order[k] == 'Y', order[k] == 'Z');
      q = q * glm::angleAxis(angles[k] * kPi / 180.0, axis);
    }
    EXPECT_NEAR(std::abs(glm::dot(glm::dquat(r[0]), q)), 1.0, 1e-6);
    for (const glm::dvec3& p : probes) {
      // Matrix product R = R0 * R1 * R2 applied to p by explicit sin/cos formulas.
      glm::dvec3 v = p;
      for (int k = 2; k >= 0; --k) v = rotate_axis(order[k], angles[k], v);
      expect_near(r[0] * glm::vec3(p), v, 1e-5);
    }
    const glm::vec3 x = r[0] * glm::vec3(1, 0, 0);
    char key[64];
    std::snprintf(key, sizeof key, "%.3f %.3f %.3f", x.x, x.y, x.z);
    distinct.insert(key);
  }
  EXPECT_EQ(distinct.size(), 6u) << "every channel order gives a different rotation";
}

TEST(Bvh, LoadReportsUnreadableFiles) {
  const std::filesystem::path dir = test::scratch_dir("bvh_load");
  const std::filesystem::path missing = dir / "missing.bvh";
  try {
    load_bvh(missing);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(missing.string() + ":", 0), 0u) << e.what();
  }
  EXPECT_THROW(load_bvh(dir), InputError);  // a folder
}

// ---------------------------------------------------------------------------------------------
// The shared mocap folder. Expected values come from shared/mocap/SOURCES.md (frames, frame
// time, joints without End Sites, End Sites, channels, unit); rest heights were measured with
// this loader (max - min Y of the rest pose incl. End Sites, in metres).

enum class Family { Snu, Cgspeed16, Cgspeed131, Imusim, Style100, Salsa };

struct MocapFile {
  const char* name;
  Family family;
  int frames;
  double frame_time;
};

struct FamilyFacts {
  const char* root;
  int joints;  // ROOT + JOINT, End Sites not counted (as in SOURCES.md)
  int end_sites;
  int channels;
  LengthUnit unit;
  double rest_height_m;
  // Why the rest height is outside 1.4-2.0 m, or nullptr.
  const char* height_exception;
};

const std::map<Family, FamilyFacts>& family_facts() {
  static const std::map<Family, FamilyFacts> facts = {
      {Family::Snu, {"pelvis", 19, 5, 60, LengthUnit::Centimetres, 1.420, nullptr}},
      {Family::Cgspeed16,
       {"Hips", 31, 7, 96, LengthUnit::CmuUnits, 1.348,
        "cgspeed: head End Site has a zero offset (no skull top), legs splay in the rest pose"}},
      {Family::Cgspeed131,
       {"Hips", 31, 7, 96, LengthUnit::CmuUnits, 1.370,
        "cgspeed: head End Site has a zero offset (no skull top), legs splay in the rest pose"}},
      {Family::Imusim, {"root", 29, 7, 90, LengthUnit::Centimetres, 1.771, nullptr}},
      {Family::Style100, {"Hips", 23, 5, 72, LengthUnit::Centimetres, 1.790, nullptr}},
      {Family::Salsa,
       {"hip", 43, 14, 132, LengthUnit::Metres, 1.193,
        "salsa: rescaled to metres by bvhacker at ~0.7 of adult size (thigh 0.29 m, hip 0.65 m "
        "above the floor); the top End Sites are the eyes"}},
  };
  return facts;
}

const MocapFile kMocapFiles[] = {
    {"16_11_walk, veer left.bvh", Family::Snu, 133, 0.0333333},
    {"16_12_walk, veer left.bvh", Family::Snu, 110, 0.0333333},
    {"16_13_walk, veer right.bvh", Family::Snu, 111, 0.0333333},
    {"16_14_walk, veer right.bvh", Family::Snu, 119, 0.0333333},
    {"16_15_walk.bvh", Family::Snu, 117, 0.0333333},
    {"16_16_walk.bvh", Family::Snu, 127, 0.0333333},
    {"16_17_walk, 90-degree left turn.bvh", Family::Snu, 129, 0.0333333},
    {"16_18_walk, 90-degree left turn.bvh", Family::Snu, 130, 0.0333333},
    {"16_19_walk, 90-degree right turn.bvh", Family::Snu, 102, 0.0333333},
    {"16_20_walk, 90-degree right turn.bvh", Family::Snu, 125, 0.0333333},
    {"16_21_walk.bvh", Family::Snu, 78, 0.0333333},
    {"16_22_walk.bvh", Family::Snu, 76, 0.0333333},
    {"16_23_walk, veer left.bvh", Family::Snu, 74, 0.0333333},
    {"16_24_walk, veer left.bvh", Family::Snu, 74, 0.0333333},
    {"16_25_walk, veer right.bvh", Family::Snu, 71, 0.0333333},
    {"16_26_walk, veer right.bvh", Family::Snu, 67, 0.0333333},
    {"16_27_walk, 90-degree left turn.bvh", Family::Snu, 60, 0.0333333},
    {"16_28_walk, 90-degree left turn.bvh", Family::Snu, 67, 0.0333333},
    {"16_29_walk, 90-degree right turn.bvh", Family::Snu, 70, 0.0333333},
    {"16_30_walk, 90-degree right turn.bvh", Family::Snu, 66, 0.0333333},
    {"16_31_walk.bvh", Family::Snu, 106, 0.0333333},
    {"16_32_walk.bvh", Family::Snu, 145, 0.0333333},
    {"16_33_slow walk, stop.bvh", Family::Snu, 71, 0.0333333},
    {"16_34_slow walk, stop.bvh", Family::Snu, 86, 0.0333333},
    {"16_47_walk.bvh", Family::Snu, 104, 0.0333333},
    {"16_58_walk.bvh", Family::Snu, 85, 0.0333333},
    {"16_11.bvh", Family::Cgspeed16, 534, 0.008333},
    {"16_15.bvh", Family::Imusim, 471, 0.00833333},
    {"131_01.bvh", Family::Cgspeed131, 994, 0.0083333},
    {"131_02.bvh", Family::Cgspeed131, 1247, 0.0083333},
    {"angry_reference.bvh", Family::Style100, 4942, 0.016667},
    {"elated_reference.bvh", Family::Style100, 5223, 0.016667},
    {"rushed_reference.bvh", Family::Style100, 3612, 0.016667},
    {"60_12_scaled.bvh", Family::Salsa, 1690, 0.008333},
    {"61_12_scaled.bvh", Family::Salsa, 1690, 0.008333},
};

const MocapFile* find_mocap(const std::string& name) {
  for (const MocapFile& f : kMocapFiles)
    if (name == f.name) return &f;
  return nullptr;
}

// World joint positions (metres) of one frame.
std::vector<glm::vec3> frame_positions(const BvhClip& clip, const Skeleton& s, int frame) {
  std::vector<glm::quat> r(s.joint_count());
  std::vector<glm::vec3> t(s.joint_count());
  std::vector<glm::mat4> w(s.joint_count());
  bvh_frame_pose(clip, frame, r, t);
  forward_kinematics(s, r, t, glm::mat4(1.0f), w);
  std::vector<glm::vec3> p;
  for (const glm::mat4& m : w) p.emplace_back(m[3]);
  return p;
}

TEST(BvhMocap, EveryFileMatchesSources) {
  CROWDSYNTH_REQUIRE_MOCAP(mocap);
  std::set<std::string> seen;
  for (const std::filesystem::path& path : test::mocap_bvh_files()) {
    const std::string name = path.filename().string();
    SCOPED_TRACE(name);
    BvhClip clip;
    ASSERT_NO_THROW(clip = load_bvh(path)) << path;
    const Skeleton s = skeleton_from_bvh(clip);
    ASSERT_NO_THROW(s.validate());
    std::vector<glm::mat4> rest(s.joint_count());
    rest_pose(s, rest);
    float lo = rest[0][3].y, hi = lo;
    for (const glm::mat4& m : rest) lo = std::min(lo, m[3].y), hi = std::max(hi, m[3].y);
    const double height = hi - lo;
    EXPECT_EQ(clip.motion.size(), static_cast<size_t>(clip.frame_count) * clip.channel_count);
    for (float v : clip.motion) ASSERT_TRUE(std::isfinite(v));

    const MocapFile* file = find_mocap(name);
    if (!file) {
      // Not in SOURCES.md (yet): it must still parse and look like a person.
      EXPECT_GT(height, 1.0) << "unlisted file " << name;
      EXPECT_LT(height, 2.2) << "unlisted file " << name;
      continue;
    }
    seen.insert(name);
    const FamilyFacts& f = family_facts().at(file->family);
    EXPECT_EQ(clip.frame_count, file->frames);
    EXPECT_DOUBLE_EQ(clip.frame_time, file->frame_time);
    EXPECT_EQ(clip.joints[0].name, f.root);
    EXPECT_EQ(static_cast<int>(std::count_if(clip.joints.begin(), clip.joints.end(),
                                             [](const BvhJoint& j) { return !j.end_site; })),
              f.joints);
    EXPECT_EQ(static_cast<int>(std::count_if(clip.joints.begin(), clip.joints.end(),
                                             [](const BvhJoint& j) { return j.end_site; })),
              f.end_sites);
    EXPECT_EQ(clip.channel_count, f.channels);
    EXPECT_EQ(clip.metres_per_unit, metres_per_unit(f.unit)) << "resolved unit";
    EXPECT_NEAR(height, f.rest_height_m, 0.005);
    if (f.height_exception) {
      EXPECT_TRUE(height < 1.4 || height > 2.0) << "no longer an exception: " << f.height_exception;
      EXPECT_GT(height, 1.1) << f.height_exception;
    } else {
      EXPECT_GE(height, 1.4);
      EXPECT_LE(height, 2.0);
    }
  }
  for (const MocapFile& f : kMocapFiles) EXPECT_TRUE(seen.count(f.name)) << "missing " << f.name;
}

TEST(BvhMocap, FirstFrameStandsOnTheFloor) {
  // Lowest joint of frame 0, in metres: every family has its feet within 8 cm of y = 0,
  // including imusim 16_15, whose ROOT OFFSET (6.939 97.422 -151.953 cm) repeats frame 0's root
  // position channels (position channels replace the OFFSET, so it is not counted twice).
  CROWDSYNTH_REQUIRE_MOCAP(mocap);
  for (const std::filesystem::path& path : test::mocap_bvh_files()) {
    const MocapFile* file = find_mocap(path.filename().string());
    if (!file) continue;
    SCOPED_TRACE(file->name);
    const BvhClip clip = load_bvh(path);
    const Skeleton s = skeleton_from_bvh(clip);
    const std::vector<glm::vec3> p = frame_positions(clip, s, 0);
    float lowest = p[0].y;
    for (const glm::vec3& v : p) lowest = std::min(lowest, v.y);
    EXPECT_GT(lowest, -0.01);
    EXPECT_LT(lowest, 0.08);
    if (file->family == Family::Imusim) {
      EXPECT_NEAR(p[0].y, 0.97422, 1e-4);
    }
  }
}

}  // namespace
}  // namespace crowdsynth
