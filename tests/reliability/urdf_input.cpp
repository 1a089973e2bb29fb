// The URDF loader against hostile files: a kinematic loop, an endless stream, urdfdom's
// multi-line messages; each a one-line std::runtime_error, never a hang.
#include <gtest/gtest.h>

#include <string>

#include "apfc/urdf/urdf_loader.hpp"

using apfc::urdf::loadChainFromUrdf;
using apfc::urdf::loadChainFromUrdfText;

namespace {

std::string link(const std::string& name) {
  return "<link name=\"" + name +
         "\"><inertial><mass value=\"1\"/><inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" "
         "ixz=\"0\" iyz=\"0\"/></inertial></link>";
}
std::string joint(const std::string& name, const std::string& parent, const std::string& child) {
  return "<joint name=\"" + name + "\" type=\"revolute\"><parent link=\"" + parent +
         "\"/><child link=\"" + child +
         "\"/><axis xyz=\"0 0 1\"/><limit effort=\"10\" velocity=\"1\" lower=\"-1\" "
         "upper=\"1\"/></joint>";
}

std::string message(const std::string& text) {
  try {
    (void)loadChainFromUrdfText(text, "robot.urdf");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(UrdfInput, LinkWithTwoParentsIsALoop) {
  const std::string text = "<robot name=\"loop\">" + link("base") + link("a") + link("b") +
                           joint("j1", "base", "a") + joint("j2", "a", "b") +
                           joint("j3", "b", "a") + "</robot>";
  const std::string m = message(text);
  ASSERT_FALSE(m.empty()) << "a loop loaded";
  EXPECT_NE(m.find("robot.urdf: link 'a'"), std::string::npos) << m;
  EXPECT_NE(m.find("kinematic loop"), std::string::npos) << m;
}

// fuzz_urdf's first finding: a link its own parent (joint2: link2 -> link2) leaked the parsed
// model through urdfdom's shared_ptr cycle (LeakSanitizer, in the ASan stage of .ci/run)
TEST(UrdfInput, LinkItsOwnParentIsALoopAndLeaksNothing) {
  const std::string text = "<robot name=\"self\">" + link("base") + link("a") + link("b") +
                           joint("j1", "base", "a") + joint("j2", "b", "b") + "</robot>";
  const std::string m = message(text);
  ASSERT_FALSE(m.empty()) << "a self-loop loaded";
  EXPECT_NE(m.find("kinematic loop"), std::string::npos) << m;
}

TEST(UrdfInput, TwoJointsIntoOneChildFromTwoParentsIsALoop) {
  const std::string text = "<robot name=\"diamond\">" + link("base") + link("a") + link("b") +
                           link("c") + joint("j1", "base", "a") + joint("j2", "base", "b") +
                           joint("j3", "a", "c") + joint("j4", "b", "c") + "</robot>";
  const std::string m = message(text);
  ASSERT_FALSE(m.empty());
  EXPECT_NE(m.find("link 'c'"), std::string::npos) << m;
}

TEST(UrdfInput, EndlessStreamIsRefusedAtTheSizeLimit) {
  try {
    (void)loadChainFromUrdf("/dev/zero");
    FAIL() << "/dev/zero loaded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/zero: file: larger than the URDF size limit"),
              std::string::npos)
        << e.what();
  }
}

TEST(UrdfInput, UrdfdomMessagesAreFoldedIntoOneLine) {
  // a joint naming a missing link: urdfdom logs its own reason
  const std::string text =
      "<robot name=\"r\">" + link("base") + joint("j1", "base", "nowhere") + "</robot>";
  const std::string m = message(text);
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  EXPECT_NE(m.find("robot.urdf: robot: not a parseable URDF document (urdfdom: "),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("nowhere"), std::string::npos) << m;
}

// fuzz_urdf's second finding: a text ending inside a UTF-8 sequence made TinyXML read past its
// end (AddressSanitizer heap-buffer-overflow in TiXmlBase::ReadName)
TEST(UrdfInput, TextCutInsideAUtf8SequenceIsRefused) {
  const std::string m = message("<robot name=\"r\"><link name=\"a\xF0\x9F");
  EXPECT_NE(m.find("robot.urdf: file: not UTF-8 text"), std::string::npos) << m;
  EXPECT_EQ(message("<robot name=\"caf\xC3\xA9\"/>").find("not UTF-8"), std::string::npos);
}

TEST(UrdfInput, NotXmlAtAll) {
  std::string m = message(std::string("\0\0\0garbage", 10));
  EXPECT_NE(m.find("not UTF-8 text (a NUL"), std::string::npos) << m;
  m = message("garbage");
  EXPECT_NE(m.find("not a parseable URDF document"), std::string::npos) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
}
