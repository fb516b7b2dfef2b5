// Dump readers: every kind of bad input gets an error naming file, line (or byte) and
// what was expected; header permutations, optional items, binary and gzip give the
// same frames as plain text.
#include <gtest/gtest.h>

#include <regex>

#include "io/atom_dump.hpp"
#include "io/contact_dump.hpp"
#include "io/dump_series.hpp"
#include "io/errors.hpp"
#include "synthetic.hpp"

using namespace chutepost;

namespace {

AtomReadOptions options() {
  AtomReadOptions o;
  o.binary_columns = test::default_columns();
  return o;
}

std::vector<AtomFrame> read_all(const std::vector<std::string> &files) {
  AtomSeries s = atom_series(files, options());
  std::vector<AtomFrame> out;
  AtomFrame f;
  while (s.next(f)) {
    out.push_back(f);
  }
  return out;
}

void expect_same(const AtomFrame &a, const AtomFrame &b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.header.step, b.header.step);
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.type, b.type);
  for (auto m :
       {&AtomFrame::x, &AtomFrame::y, &AtomFrame::z, &AtomFrame::vx, &AtomFrame::vy, &AtomFrame::vz,
        &AtomFrame::fx, &AtomFrame::fy, &AtomFrame::fz, &AtomFrame::radius, &AtomFrame::mass}) {
    EXPECT_EQ(a.*m, b.*m);
  }
}

// The error message of reading `content` as an atom dump.
std::string error_of(const std::string &content, const std::string &name = "bad.txt") {
  test::TempDir dir;
  const std::string path = dir.file(name);
  test::write_file(path, content);
  try {
    read_all({path});
  } catch (const InputError &e) {
    return e.what();
  } catch (const UsageError &e) {
    return std::string("usage: ") + e.what();
  }
  return "no error";
}

std::string good_frame() {
  return test::text_frame(test::random_frame(100, 5, 1));
}

std::string replace(std::string s, const std::string &from, const std::string &to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

} // namespace

TEST(Parser, EmptyFile) {
  EXPECT_NE(error_of("").find("empty file"), std::string::npos) << error_of("");
}

TEST(Parser, NotADump) {
  const auto e = error_of("hello world\n1 2 3\n");
  EXPECT_NE(e.find("bad.txt:1: expected 'ITEM: TIMESTEP'"), std::string::npos) << e;
}

TEST(Parser, MissingColumnSaysWhichAndHowToAddIt) {
  test::TextOptions opt;
  opt.columns = {"id", "type", "x", "y", "z", "vx", "vy", "vz", "mass"};
  const auto e = error_of(test::text_frame(test::random_frame(1, 3, 2), opt));
  EXPECT_NE(e.find("'radius' or 'diameter'"), std::string::npos) << e;
  EXPECT_NE(e.find("dump custom"), std::string::npos) << e;
  opt.columns = {"id", "type", "x", "y", "z", "radius"};
  const auto e2 = error_of(test::text_frame(test::random_frame(1, 3, 2), opt));
  EXPECT_NE(e2.find("column 'vx vy vz' (add 'vx vy vz' to the dump custom line)"),
            std::string::npos)
      << e2;
}

TEST(Parser, WrongNumberOfFields) {
  std::string s = good_frame();
  const auto line10 = s.find('\n', s.find("ITEM: ATOMS")) + 1;
  s.insert(s.find('\n', line10), " 7");
  const auto e = error_of(s);
  EXPECT_NE(e.find("bad.txt:10: expected 13 fields, found 14"), std::string::npos) << e;
}

TEST(Parser, NonNumericAndNonFinite) {
  std::string s = good_frame();
  const auto at = s.find('\n', s.find("ITEM: ATOMS")) + 1; // first atom line
  std::string nonnum = s, nonfin = s;
  nonnum.replace(nonnum.find(' ', at) + 1, 1, "x"); // type -> x...
  const auto e = error_of(nonnum);
  EXPECT_NE(e.find("bad.txt:10: expected atom type"), std::string::npos) << e;
  const auto zpos = [&] {
    std::size_t p = at;
    for (int k = 0; k < 4; ++k)
      p = nonfin.find(' ', p) + 1;
    return p;
  }();
  nonfin.replace(zpos, nonfin.find(' ', zpos) - zpos, "nan");
  const auto e2 = error_of(nonfin);
  EXPECT_NE(e2.find("bad.txt:10: expected z (finite number), found 'nan'"), std::string::npos)
      << e2;
}

TEST(Parser, AtomCountDisagreesWithLines) {
  const auto s = replace(good_frame(), "ITEM: NUMBER OF ATOMS\n11", "ITEM: NUMBER OF ATOMS\n12") +
                 good_frame();
  const auto e = error_of(s);
  EXPECT_NE(e.find("expected 12 atom lines (NUMBER OF ATOMS), found the next ITEM after 11"),
            std::string::npos)
      << e;
}

TEST(Parser, DuplicateIds) {
  auto f = test::random_frame(5, 4, 3);
  f.id[2] = f.id[1];
  const auto e = error_of(test::text_frame(f));
  EXPECT_NE(e.find("unique atom ids"), std::string::npos) << e;
  EXPECT_NE(e.find("atom id 2 twice"), std::string::npos) << e;
}

TEST(Parser, TriclinicBoxIsRefused) {
  std::string s = replace(good_frame(), "ITEM: BOX BOUNDS pp pp fm\n0 6\n0 4\n-3 40",
                          "ITEM: BOX BOUNDS xy xz yz pp pp fm\n0 6 0\n0 4 0\n-3 40 0");
  const auto e = error_of(s);
  EXPECT_NE(e.find("expected an orthogonal box, found a triclinic box"), std::string::npos) << e;
}

TEST(Parser, LocalDumpGivenAsAtomDump) {
  const auto e = error_of("ITEM: TIMESTEP\n1\nITEM: NUMBER OF ENTRIES\n0\n");
  EXPECT_NE(e.find("a local dump"), std::string::npos) << e;
}

TEST(Parser, TruncatedLastFrameIsSkippedWithAWarning) {
  test::TempDir dir;
  const auto a = test::random_frame(10, 8, 4), b = test::random_frame(20, 8, 5);
  std::string s = test::text_frame(a) + test::text_frame(b);
  s.resize(s.size() - 40); // cut inside the last atom lines
  test::write_file(dir.file("run.txt"), s);
  AtomSeries series = atom_series({dir.file("run.txt")}, options());
  AtomFrame f;
  ASSERT_TRUE(series.next(f));
  EXPECT_EQ(f.header.step, 10);
  EXPECT_FALSE(series.next(f));
  ASSERT_EQ(series.warnings().size(), 1u);
  EXPECT_NE(series.warnings()[0].find("truncated last frame"), std::string::npos);
}

TEST(Parser, TruncatedFrameBeforeTheLastFileIsAnError) {
  test::TempDir dir;
  std::string s = test::text_frame(test::random_frame(10, 8, 4));
  s.resize(s.size() - 40);
  test::write_file(dir.file("a.txt"), s);
  test::write_file(dir.file("b.txt"), test::text_frame(test::random_frame(20, 8, 5)));
  EXPECT_THROW(read_all({dir.file("a.txt"), dir.file("b.txt")}), TruncatedFrame);
}

TEST(Parser, FilesAreOrderedByTimestepNotName) {
  test::TempDir dir;
  test::write_text(dir.file("atoms.900.txt"), {test::random_frame(900, 3, 1)});
  test::write_text(dir.file("atoms.1000.txt"), {test::random_frame(1000, 3, 2)});
  test::write_text(dir.file("atoms.80.txt"), {test::random_frame(80, 3, 3)});
  const auto frames = read_all(expand_inputs({dir.file("atoms.*.txt")}));
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0].header.step, 80);
  EXPECT_EQ(frames[1].header.step, 900);
  EXPECT_EQ(frames[2].header.step, 1000);
}

TEST(Parser, DuplicateTimestepsAreAnError) {
  test::TempDir dir;
  test::write_text(dir.file("a.txt"), {test::random_frame(5, 3, 1)});
  test::write_text(dir.file("b.txt"), {test::random_frame(5, 3, 2)});
  try {
    read_all({dir.file("a.txt"), dir.file("b.txt")});
    FAIL() << "no error";
  } catch (const InputError &e) {
    EXPECT_NE(std::string(e.what()).find("duplicate or out-of-order"), std::string::npos);
  }
}

TEST(Parser, PermutedColumnsExtraItemsBinaryAndGzipGiveTheSameFrames) {
  test::TempDir dir;
  const std::vector<AtomFrame> frames{test::random_frame(0, 50, 1),
                                      test::random_frame(1250, 50, 2)};
  test::write_text(dir.file("plain.txt"), frames);
  test::TextOptions permuted;
  permuted.columns = {"mass", "z",  "vz", "id",       "fx", "x",  "type",
                      "vy",   "fz", "y",  "diameter", "vx", "fy", "type"};
  permuted.extra_items = true;
  test::write_text(dir.file("permuted.txt"), frames, permuted);
  test::write_binary(dir.file("frames.bin"), frames);
  std::string text;
  for (const auto &f : frames) {
    text += test::text_frame(f);
  }
  test::write_gz(dir.file("plain.txt.gz"), text);
  const auto plain = read_all({dir.file("plain.txt")});
  for (const char *other : {"permuted.txt", "frames.bin", "plain.txt.gz"}) {
    const auto got = read_all({dir.file(other)});
    ASSERT_EQ(got.size(), plain.size()) << other;
    for (std::size_t k = 0; k < got.size(); ++k) {
      SCOPED_TRACE(other);
      expect_same(got[k], plain[k]);
    }
  }
}

TEST(Parser, BinaryErrorsGiveByteOffsets) {
  test::TempDir dir;
  test::write_binary(dir.file("f.bin"), {test::random_frame(3, 4, 1)});
  AtomReadOptions opt = options();
  opt.binary_columns.pop_back(); // one column short
  AtomSeries s = atom_series({dir.file("f.bin")}, opt);
  AtomFrame f;
  try {
    s.next(f);
    FAIL() << "no error";
  } catch (const InputError &e) {
    EXPECT_NE(std::string(e.what()).find(
                  "f.bin: byte 0: expected 12 values per atom (the columns given), found 13"),
              std::string::npos)
        << e.what();
  }
}

TEST(Parser, ContactDumpColumnsComeFromTheKeywords) {
  test::TempDir dir;
  const std::string s =
      "ITEM: TIMESTEP\n7\nITEM: NUMBER OF ENTRIES\n1\nITEM: BOX BOUNDS pp pp fm\n0 6\n0 4\n-3 40\n"
      "ITEM: ENTRIES c_c[1] c_c[2] c_c[3] c_c[4] c_c[5] c_c[6] c_c[7] c_c[8] c_c[9] c_c[10] "
      "c_c[11] c_c[12] c_c[13] c_c[14] c_c[15] c_c[16] c_c[17] c_c[18] c_c[19] c_c[20] c_c[21] "
      "c_c[22] \n"
      "1 2 3 1 2 4 5 9 0 0.1 0.2 -3 0 0 -3 0.1 0.2 0 0.001 1 2 3.5 \n";
  test::write_file(dir.file("c.txt"), s);
  ContactDumpReader r(dir.file("c.txt"), contact_layout(default_pair_keywords(), false));
  ContactFrame f;
  ASSERT_TRUE(r.next(f));
  EXPECT_EQ(f.id_i[0], 5);
  EXPECT_EQ(f.id_j[0], 9);
  EXPECT_EQ(f.force[0][2], -3.0);
  EXPECT_EQ(f.contact_point[0][2], 3.5);
  EXPECT_EQ(f.delta[0], 0.001);
  // the same dump read with a keyword list of another layout is refused, not misread
  ContactDumpReader wrong(dir.file("c.txt"), contact_layout({"pos", "id", "force"}, false));
  try {
    wrong.next(f);
    FAIL() << "no error";
  } catch (const InputError &e) {
    EXPECT_NE(std::string(e.what()).find(
                  "expected 12 columns (contact keywords 'pos id force'), found 22"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(contact_layout({"pos", "id", "force", "spin"}, false), UsageError);
}
