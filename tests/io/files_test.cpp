// Bounded input: files read within a cap and only when regular, nesting refused before a
// parsing library recurses, and input quoted in messages as a short printable excerpt.
#include "sticky/io/files.h"

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "temp_dir.h"
#include "test_support.h"

namespace sticky::io {
namespace {

namespace fs = std::filesystem;

class Files : public sticky::testing::TempDirTest {
 protected:
  std::string Write(const std::string& name, const std::string& text) {
    const std::string p = P(name);
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
};

// the message ReadInputFile throws for path, or "" when it reads
std::string Refusal(const std::string& path, size_t cap) {
  try {
    ReadInputFile(path, cap, "test file");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST_F(Files, AFileWithinItsCapIsReadWhole) {
  const std::string text("a,b\n\0c\r\n", 8);
  EXPECT_EQ(ReadInputFile(Write("ok.csv", text), 8, "test file"), text);
  EXPECT_EQ(ReadInputFile(Write("empty.csv", ""), 8, "test file"), "");
}

TEST_F(Files, AFileOverItsCapIsRefusedNamingTheCap) {
  const std::string p = Write("big.csv", std::string((size_t{1} << 20) + 1, 'x'));
  const std::string why = Refusal(p, size_t{1} << 20);
  EXPECT_NE(why.find(p), std::string::npos) << why;
  EXPECT_NE(why.find("1 MiB cap"), std::string::npos) << why;
  EXPECT_EQ(Refusal(p, size_t{2} << 20), "");
}

TEST_F(Files, DevicesPipesAndFoldersAreRefusedAtOnce) {
  EXPECT_NE(Refusal("/dev/zero", kMaxCsvBytes).find("not a regular file"), std::string::npos);
  EXPECT_NE(Refusal(dir_.string(), kMaxCsvBytes).find("is a folder"), std::string::npos);
  EXPECT_NE(Refusal((dir_ / "missing").string(), kMaxCsvBytes).find("No such file"),
            std::string::npos);
  // a FIFO with no writer: refused without waiting for one
  const std::string fifo = (dir_ / "fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_NE(Refusal(fifo, kMaxCsvBytes).find("not a regular file"), std::string::npos);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
}

TEST(Excerpt, EscapesControlBytesAndCutsLongText) {
  EXPECT_EQ(Excerpt("1.5"), "1.5");
  EXPECT_EQ(Excerpt(std::string("a\nb\rc\td\x01\x7f\xff", 10)), "a\\nb\\rc\\td\\x01\\x7f\\xff");
  EXPECT_EQ(Excerpt(std::string(100, 'x'), 40), std::string(40, 'x') + "...");
  EXPECT_EQ(Excerpt(std::string(40, 'x'), 40), std::string(40, 'x'));
}

// the message CheckTomlNesting throws, or "" when the text passes
std::string TomlRefusal(const std::string& text) {
  try {
    CheckTomlNesting(text, "t.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TomlNesting, AKeyOfThousandsOfPartsIsRefusedOnItsLine) {
  std::string key = "a";
  for (int i = 0; i < 31000; ++i) key += ".a";
  const std::string why = TomlRefusal("seconds = 10\n\n" + key + " = 1\n");
  EXPECT_EQ(why, "t.toml:3: a key of more than 32 dotted parts");
  // in a header and in an inline table too
  EXPECT_NE(TomlRefusal("[" + key + "]\n"), "");
  EXPECT_NE(TomlRefusal("x = { " + key + " = 1 }\n"), "");
  // the cap itself passes
  std::string ok = "a";
  for (int i = 1; i < kMaxTomlKeyParts; ++i) ok += ".a";
  EXPECT_EQ(TomlRefusal(ok + " = 1\n[" + ok + "]\n[[" + ok + "]]\n"), "");
}

TEST(TomlNesting, ArraysAndTablesDeeperThanTheCapAreRefused) {
  const int deep = 40000;
  EXPECT_EQ(TomlRefusal("a = 1\nx = " + std::string(deep, '[') + std::string(deep, ']') + "\n"),
            "t.toml:2: arrays or tables nested more than 32 deep");
  std::string tables = "x = ";
  for (int i = 0; i < 100; ++i) tables += "{ a = ";
  EXPECT_NE(TomlRefusal(tables + "1" + std::string(100, '}') + "\n"), "");
  const int cap = kMaxTomlNesting;
  EXPECT_EQ(TomlRefusal("x = " + std::string(cap, '[') + std::string(cap, ']') + "\n"), "");
}

TEST(TomlNesting, StringsCommentsAndNumbersAreNotCounted) {
  const std::string brackets(100, '[');
  const std::string dots(100, '.');
  EXPECT_EQ(TomlRefusal("a = \"" + brackets + dots + "\"\nb = '" + brackets + "'\n# " + brackets +
                        "\nc = \"\"\"\n" + brackets + "\n" + dots + "\"\"\"\nd = 1.5\n" +
                        "e = [1.5, 2.5, {f = 3.5}]\n\"g.h\".i = 2\n"),
            "");
  // a line counted inside a multi-line string still names the right line
  EXPECT_EQ(TomlRefusal("a = '''\n\n'''\nb = " + std::string(40, '[') + "\n"),
            "t.toml:4: arrays or tables nested more than 32 deep");
}

TEST(TomlNesting, EveryScenarioShippedPasses) {
  int n = 0;
  for (const auto& e :
       fs::directory_iterator(std::string(STICKY_SOURCE_DIR) + "/assets/scenarios")) {
    if (e.path().extension() != ".toml") continue;
    std::ifstream in(e.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(TomlRefusal(text), "") << e.path();
    ++n;
  }
  EXPECT_GE(n, 5);
}

std::string XmlRefusal(const std::string& text) {
  try {
    CheckXmlNesting(text, "r.urdf");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(XmlNesting, ElementsDeeperThanTheCapAreRefusedOnTheirLine) {
  const int deep = 37500;
  std::string xml = "<robot name=\"r\">\n";
  for (int i = 0; i < deep; ++i) xml += "<a>";
  for (int i = 0; i < deep; ++i) xml += "</a>";
  EXPECT_EQ(XmlRefusal(xml + "</robot>\n"), "r.urdf:2: elements nested more than 64 deep");
  std::string ok = "<?xml version=\"1.0\"?>\n<!-- <a><a> -->";
  for (int i = 0; i < kMaxXmlDepth; ++i) ok += "<a x=\"/>\" y='>'><b/><![CDATA[<c><c>]]>";
  for (int i = 0; i < kMaxXmlDepth; ++i) ok += "</a>";
  EXPECT_EQ(XmlRefusal(ok), "");
  // siblings do not add up
  std::string wide = "<robot>";
  for (int i = 0; i < 1000; ++i) wide += "<link name=\"l\"><visual/></link>";
  EXPECT_EQ(XmlRefusal(wide + "</robot>"), "");
}

TEST(XmlNesting, TheHumanoidPasses) {
  std::ifstream in(sticky::testing::HumanoidUrdf());
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(text.size(), 1000u);
  EXPECT_EQ(XmlRefusal(text), "");
}

}  // namespace
}  // namespace sticky::io
