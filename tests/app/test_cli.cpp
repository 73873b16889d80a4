// The froth program as a user meets it: help texts, exit statuses, messages for bad input,
// and no file lost or half-written.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/wait.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "geometry/io/snapshot.hpp"
#include "support.hpp"

using froth::test::ScratchDir;

namespace {

using Result = froth::test::CommandResult;
using froth::test::slurp;

Result run(const std::string& args, const ScratchDir& dir) { return froth::test::froth_command(args, dir); }

}  // namespace

TEST(Cli, HelpExplainsEveryOptionWithItsDefault) {
  ScratchDir dir("cli_help");
  EXPECT_EQ(run("--help", dir).status, 0);
  const Result g = run("generate --help", dir);
  EXPECT_EQ(g.status, 0);
  for (const char* opt : {"--bubbles", "--mean-area", "--seed", "--pressure", "--lloyd",
                          "--lattice", "--output", "--force", "(=1000)", "(=random)", "(=0)"})
    EXPECT_NE(g.out.find(opt), std::string::npos) << opt;
  const Result v = run("validate --help", dir);
  EXPECT_EQ(v.status, 0);
  EXPECT_NE(v.out.find("--json"), std::string::npos);
  const Result e = run("export --help", dir);
  EXPECT_EQ(e.status, 0);
  for (const char* opt : {"--format", "--output", "--tolerance", "--width", "(=900)"})
    EXPECT_NE(e.out.find(opt), std::string::npos) << opt;
}

TEST(Cli, GenerateValidateExport) {
  ScratchDir dir("cli_gve");
  const std::string f = dir.file("f.h5");
  EXPECT_EQ(run("generate --bubbles 200 --seed 3 --lloyd 2 -o " + f, dir).status, 0);
  const Result v = run("validate " + f + " --json", dir);
  EXPECT_EQ(v.status, 0) << v.err;
  EXPECT_EQ(v.out.find('\n'), v.out.size() - 1) << "one line: " << v.out;
  const nlohmann::json j = nlohmann::json::parse(v.out);
  EXPECT_EQ(j.at("valid"), true);
  EXPECT_EQ(j.at("bubbles"), 200);
  EXPECT_EQ(j.at("vertices"), 400);
  EXPECT_EQ(j.at("films"), 600);
  for (const char* key : {"mu2", "energy", "energy_ratio", "mean_area", "area_cv"})
    EXPECT_TRUE(j.at(key).is_number()) << key << " in " << v.out;
  EXPECT_TRUE(j.at("p").is_object());
  EXPECT_TRUE(j.at("p").contains("6"));
  EXPECT_EQ(j.at("problems"), nlohmann::json::array());
  for (const char* fmt : {"svg", "vtp", "arr", "fe"}) {
    const std::string out = dir.file(std::string("f.") + fmt);
    EXPECT_EQ(run("export " + f + " --format " + fmt + " -o " + out, dir).status, 0) << fmt;
    EXPECT_GT(std::filesystem::file_size(out), 1000u) << fmt;
    // Without -o: the snapshot's name with the format's extension, beside it; not over an
    // existing file without --force.
    const std::string beside = dir.file(std::string("g.") + fmt);
    std::filesystem::copy_file(f, dir.file("g.h5"), std::filesystem::copy_options::overwrite_existing);
    const Result e = run("export " + dir.file("g.h5") + " --format " + fmt, dir);
    EXPECT_EQ(e.status, 0) << fmt << e.err;
    EXPECT_NE(e.out.find(beside), std::string::npos) << e.out;
    EXPECT_GT(std::filesystem::file_size(beside), 1000u) << fmt;
    EXPECT_EQ(run("export " + dir.file("g.h5") + " --format " + fmt, dir).status, 2) << fmt;
  }
}

TEST(Cli, InvalidFrothExitsOneAndListsTheElements) {
  ScratchDir dir("cli_invalid");
  froth::Froth f = froth::test::random_froth(100, 5);
  f.kappa[42] = 3.0 / froth::norm(f.chord(84));  // beyond a semicircle
  froth::write_snapshot(f, dir.file("bad.h5"));
  const Result r = run("validate " + dir.file("bad.h5"), dir);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("film 42"), std::string::npos) << r.out;
  const Result j = run("validate --json " + dir.file("bad.h5"), dir);
  EXPECT_EQ(j.status, 1);
  const nlohmann::json report = nlohmann::json::parse(j.out);
  EXPECT_EQ(report.at("valid"), false);
  // Every statistic is there, null: a reader finds the same keys for any froth.
  for (const char* key : {"mean_sides", "mu2", "mean_area", "area_cv", "energy", "energy_ratio", "p", "stress_xy",
                          "n1", "stress_film_trace", "pressure_part"})
    EXPECT_TRUE(report.contains(key) && report.at(key).is_null()) << key;
  bool semicircle = false;
  for (const auto& p : report.at("problems"))
    semicircle = semicircle || (p.at("kind") == "beyond_semicircle" &&
                                std::find(p.at("ids").begin(), p.at("ids").end(), 42) != p.at("ids").end());
  EXPECT_TRUE(semicircle) << j.out;
}

TEST(Cli, BadInputsGiveStatusTwoAndAMessage) {
  ScratchDir dir("cli_bad");
  struct Case {
    std::string args, message;
  };
  const std::string f = dir.file("f.h5");
  ASSERT_EQ(run("generate --bubbles 50 -o " + f, dir).status, 0);
  const std::string all = slurp(f);
  std::ofstream(dir.file("trunc.h5"), std::ios::binary) << all.substr(0, all.size() / 2);
  const Case cases[] = {
      {"validate " + dir.file("missing.h5"), "no such file"},
      {"validate " + dir.file("trunc.h5"), "trunc.h5"},
      {"export " + dir.file("trunc.h5") + " --format svg -o " + dir.file("t.svg"), "trunc.h5"},
      {"generate --bubbles 0 -o " + dir.file("z.h5"), "--bubbles must be at least 1"},
      {"generate --bubbles 100 --mean-area -5 -o " + dir.file("z.h5"), "--mean-area"},
      {"generate --bubbles 100 --lattice square -o " + dir.file("z.h5"), "--lattice"},
      {"generate --bubbles 7 --lattice hex -o " + dir.file("z.h5"), "factorisation"},
      {"generate --bubbles 3 -o " + dir.file("z.h5"), "too few"},
      {"generate --bubbles 100 --bogus 1 -o " + dir.file("z.h5"), "bogus"},
      {"generate -o " + dir.file("z.h5"), "bubbles"},
      {"export " + f + " --format png -o " + dir.file("x.png"), "unknown --format"},
      {"frobnicate", "unknown command"},
  };
  for (const Case& c : cases) {
    const Result r = run(c.args, dir);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("z.h5")));
}

TEST(Cli, ExistingOutputIsKeptWithoutForce) {
  ScratchDir dir("cli_force");
  const std::string f = dir.file("f.h5");
  ASSERT_EQ(run("generate --bubbles 50 -o " + f, dir).status, 0);
  const std::string before = slurp(f);
  const Result r = run("generate --bubbles 60 -o " + f, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--force"), std::string::npos);
  EXPECT_EQ(slurp(f), before);
  EXPECT_EQ(run("generate --bubbles 60 --force -o " + f, dir).status, 0);
  EXPECT_NE(slurp(f), before);
}

// Issue 12, case 6: a damaged snapshot with a non-finite time or box still gets valid JSON
// from validate --json (null where JSON has no number), and is reported invalid.
TEST(Cli, ValidateJsonStaysJsonForNonFiniteValues) {
  ScratchDir dir("cli_json_values");
  froth::Froth f = froth::test::random_froth(30, 1);
  f.time = std::nan("");
  froth::write_snapshot(f, dir.file("t.h5"));
  const Result r = run("validate " + dir.file("t.h5") + " --json", dir);
  EXPECT_TRUE(nlohmann::json::parse(r.out).at("time").is_null()) << r.out;
  for (const char* bad : {"nan", "inf"}) EXPECT_EQ(r.out.find(bad), std::string::npos) << r.out;
  EXPECT_EQ(r.out.front(), '{');
}

// Issue 12, case 1: a huge next_bubble_id (ids are never reused, so it is legal, if odd) no
// longer makes validate, export or run allocate a table that size and abort.
TEST(Cli, HugeNextBubbleIdIsNoAllocation) {
  ScratchDir dir("cli_next_id");
  for (int64_t next : {int64_t{1000000000000}, int64_t{1} << 62}) {
    froth::Froth f = froth::test::random_froth(30, 1);
    f.next_bubble_id = next;
    std::filesystem::remove(dir.file("f.h5"));
    froth::write_snapshot(f, dir.file("f.h5"));
    const Result v = run("validate " + dir.file("f.h5"), dir);
    EXPECT_EQ(v.status, 0) << next << ": " << v.err;
    const Result e = run("export " + dir.file("f.h5") + " --format svg --force -o " + dir.file("f.svg"), dir);
    EXPECT_EQ(e.status, 0) << next << ": " << e.err;
  }
}

// Exports stream to their file. A write the machine refuses (a file size limit here, which
// fails writes with EFBIG where a full disk fails them with ENOSPC) in the middle of the
// stream gives status 3 and the cause, the file it was to replace byte for byte as it was,
// and no temporary left.
TEST(Cli, AnExportTheDiskRefusesLeavesTheOldFile) {
  ScratchDir dir("cli_export_refused");
  ASSERT_EQ(run("generate --bubbles 2000 --seed 4 -o " + dir.file("f.h5"), dir).status, 0);
  for (const char* fmt : {"vtp", "svg", "fe"}) {
    SCOPED_TRACE(fmt);
    const std::string out = dir.file(std::string("f.") + fmt);
    std::ofstream(out) << "an earlier export\n";
    // 200 blocks of 512 bytes: more than the stream's buffer, less than the file (1-3 MB).
    const std::string cmd = "ulimit -f 200; " + std::string(FROTH_EXE) + " export " + dir.file("f.h5") +
                            " --format " + fmt + " --force -o " + out + " 2> " + dir.file("e.txt");
    const int raw = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(raw)) << "killed by signal " << WTERMSIG(raw);
    EXPECT_EQ(WEXITSTATUS(raw), 3) << slurp(dir.file("e.txt"));
    EXPECT_NE(slurp(dir.file("e.txt")).find("File too large"), std::string::npos) << slurp(dir.file("e.txt"));
    EXPECT_EQ(slurp(out), "an earlier export\n");
    EXPECT_FALSE(std::filesystem::exists(out + ".tmp"));
    const Result ok = run("export " + dir.file("f.h5") + " --format " + fmt + " --force -o " + out, dir);
    ASSERT_EQ(ok.status, 0) << ok.err;
    EXPECT_GT(slurp(out).size(), 200u * 512u);
  }
}

// An arrangement that cannot fit in memory (CGAL's exact arrangement takes about 1.5 kB a
// segment) is refused at once with status 3, its size and what to change, instead of being
// built until the kernel kills the process. Here curved films cut to a tolerance of 1e-9 give
// a thousand pieces each, millions of segments, against an address space of 2 GB.
TEST(Cli, AnArrangementTooLargeForMemoryIsRefusedAtOnce) {
  ScratchDir dir("cli_arr_memory");
  froth::Froth f = froth::test::random_froth(2000, 5, 4);
  froth::test::curve_films(f, 0.2, 7);
  froth::fill_gas(f, 1.0);
  froth::write_snapshot(f, dir.file("f.h5"));
  const std::string cmd = "ulimit -v 2000000; " + std::string(FROTH_EXE) + " export " + dir.file("f.h5") +
                          " --format arr --tolerance 1e-9 -o " + dir.file("f.arr") + " 2> " + dir.file("e.txt");
  const int raw = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(raw)) << "killed by signal " << WTERMSIG(raw);
  const std::string err = slurp(dir.file("e.txt"));
  EXPECT_EQ(WEXITSTATUS(raw), 3) << err;
  EXPECT_NE(err.find("segments"), std::string::npos) << err;
  EXPECT_NE(err.find("raise --tolerance"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("f.arr")));
  // At the default tolerance it fits, and is written.
  const std::string ok = "ulimit -v 2000000; " + std::string(FROTH_EXE) + " export " + dir.file("f.h5") +
                         " --format arr -o " + dir.file("f.arr") + " 2> " + dir.file("e.txt");
  const int raw_ok = std::system(ok.c_str());
  ASSERT_TRUE(WIFEXITED(raw_ok));
  EXPECT_EQ(WEXITSTATUS(raw_ok), 0) << slurp(dir.file("e.txt"));
  EXPECT_TRUE(std::filesystem::exists(dir.file("f.arr")));
}

// Issue 12, case 10b: values that used to wrap or mean something else are refused, exit 2.
TEST(Cli, WrappingAndNonFiniteFlagsAreRefused) {
  ScratchDir dir("cli_wrapping");
  const Result seed = run("generate --bubbles 50 --seed -1 -o " + dir.file("a.h5"), dir);
  EXPECT_EQ(seed.status, 2) << seed.err;
  EXPECT_NE(seed.err.find("--seed"), std::string::npos) << seed.err;
  const Result area = run("generate --bubbles 50 --mean-area 1e300 -o " + dir.file("b.h5"), dir);
  EXPECT_EQ(area.status, 2) << area.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("a.h5")) || std::filesystem::exists(dir.file("b.h5")));
  ASSERT_EQ(run("generate --bubbles 50 -o " + dir.file("c.h5"), dir).status, 0);
  for (const char* tol : {"nan", "inf", "-1"}) {
    const Result t = run("export " + dir.file("c.h5") + " --format vtp --tolerance " + tol + " -o " + dir.file("c.vtp"), dir);
    EXPECT_EQ(t.status, 2) << tol << ": " << t.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("c.vtp"))) << tol;
  }
}

namespace {

// Flips the high byte of the datatype size in the header message of attribute "format" (its
// name follows version, reserved byte, name size, datatype size, dataspace size): in a file
// without checksums libhdf5 read far past the header and crashed.
void damage_format_header(const std::string& path) {
  std::string b = slurp(path);
  const size_t at = b.find("format");
  ASSERT_NE(at, std::string::npos);
  ASSERT_GE(at, 3u);
  b[at - 3] = static_cast<char>(b[at - 3] ^ 0x80);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << b;
}

}  // namespace

// Issue 12, case 3: one flipped byte in an attribute header. Files froth writes carry
// checksums, so libhdf5 refuses the header; in a file of HDF5's original format (h5py's
// default) libhdf5 itself crashed, which froth now sees from a child process.
TEST(Cli, DamagedAttributeHeaderIsAMessageNotACrash) {
  ScratchDir dir("cli_attr_header");
  const std::string mine = dir.file("mine.h5"), old = dir.file("old.h5");
  ASSERT_EQ(run("generate --bubbles 200 --seed 1 -o " + mine, dir).status, 0);
  {
    // The same snapshot in HDF5's original format, as froth wrote it before (and h5py writes
    // by default): root attributes written first, in their order, then the groups copied.
    const hid_t src = H5Fopen(mine.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t dst = H5Fcreate(old.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    for (const char* name : {"format", "version", "Lx", "Ly", "tilt", "strain", "time", "next_bubble_id", "row_time"}) {
      const hid_t a = H5Aopen(src, name, H5P_DEFAULT);
      const hid_t type = H5Aget_type(a), space = H5Screate(H5S_SCALAR);
      std::vector<char> buf(H5Tget_size(type));
      H5Aread(a, type, buf.data());
      const hid_t b = H5Acreate2(dst, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
      H5Awrite(b, type, buf.data());
      H5Aclose(b);
      H5Sclose(space);
      H5Tclose(type);
      H5Aclose(a);
    }
    for (const char* g : {"vertices", "films", "halfedges", "bubbles", "parameters"})
      H5Ocopy(src, g, dst, g, H5P_DEFAULT, H5P_DEFAULT);
    H5Fclose(dst);
    H5Fclose(src);
  }
  ASSERT_EQ(run("validate " + old, dir).status, 0);  // readable before the damage
  damage_format_header(old);
  damage_format_header(mine);
  for (const std::string& f : {old, mine})
    for (const std::string& cmd : {"validate " + f, "export " + f + " --format svg -o " + dir.file("f.svg")}) {
      const Result r = run(cmd, dir);
      EXPECT_EQ(r.status, 2) << cmd << ": " << r.err;
      EXPECT_NE(r.err.find(f), std::string::npos) << r.err;
      EXPECT_NE(r.err.find("damaged"), std::string::npos) << r.err;
    }
}

// Issue 12, case 13: a file size limit no longer kills an export or a generate with SIGXFSZ
// and a NAME.tmp left behind, and a memory limit is a message, not an uncaught bad_alloc:
// status 3 (the machine's trouble), the output file absent and no temporary.
TEST(Cli, MachineLimitsGiveStatusThreeAndLeaveNoTemporary) {
  ScratchDir dir("cli_limits");
  const std::string f = dir.file("f.h5");
  ASSERT_EQ(run("generate --bubbles 200 --seed 1 -o " + f, dir).status, 0);
  auto limited = [&](const std::string& limit, const std::string& args) {
    const std::string cmd = limit + "; " + std::string(FROTH_EXE) + " " + args + " > " +
                            dir.file("o.txt") + " 2> " + dir.file("e.txt");
    const int raw = std::system(cmd.c_str());
    return Result{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(dir.file("o.txt")), slurp(dir.file("e.txt"))};
  };
  for (const std::string fmt : {"svg", "vtp", "fe", "arr"}) {
    const std::string out = dir.file("f." + fmt);
    const Result r = limited("ulimit -f 4", "export " + f + " --format " + fmt + " -o " + out);
    EXPECT_EQ(r.status, 3) << fmt << ": " << r.err;
    EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << fmt;
    EXPECT_FALSE(std::filesystem::exists(out + ".tmp")) << fmt;
  }
  const Result g = limited("ulimit -f 20", "generate --bubbles 2000 -o " + dir.file("g.h5"));
  EXPECT_EQ(g.status, 3) << g.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("g.h5")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("g.h5.tmp")));
  const Result m = limited("ulimit -v 262144", "generate --bubbles 3000000 -o " + dir.file("m.h5"));
  EXPECT_EQ(m.status, 3) << m.err;
  EXPECT_NE(m.err.find("out of memory"), std::string::npos) << m.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("m.h5")));
}

// Issue 12, case 12: file-system errors (a symbolic-link loop, a directory that cannot be
// made) are messages with status 2 that name the path, not an uncaught
// std::filesystem::filesystem_error (abort, status 134).
TEST(Cli, FileSystemErrorsAreMessages) {
  ScratchDir dir("cli_fs");
  const std::string a = dir.file("loop_a"), b = dir.file("loop_b");
  std::filesystem::create_symlink(b, a);
  std::filesystem::create_symlink(a, b);
  const std::string scene = std::string(FROTH_SOURCE_DIR) + "/data/scenes/demo.ini";
  for (const std::string& cmd :
       {"validate " + a + "/f.h5", "validate " + a, "export " + a + " --format svg -o " + dir.file("x.svg"),
        "run " + scene + " --set froth.bubbles=50 -o " + a + "/r", "run --resume " + a,
        "run " + a}) {
    const Result r = run(cmd, dir);
    EXPECT_EQ(r.status, 2) << cmd << ": " << r.err;
    EXPECT_NE(r.err.find("loop_a"), std::string::npos) << cmd << ": " << r.err;
  }
  // A run directory below a regular file cannot be made.
  std::ofstream(dir.file("plain")) << "x";
  const Result r = run("run " + scene + " --set froth.bubbles=50 -o " + dir.file("plain") + "/r", dir);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("plain"), std::string::npos) << r.err;
}

// Issue 12, case 7: export no longer draws an invalid froth silently. Crossing films (found
// only by the exact check, which export used to skip) and an
// arc beyond a semicircle: the picture is written with the problems marked in red and the
// command says so and exits 1; other formats write nothing. A film with its ends swapped
// breaks the network: nothing can be drawn, nothing is written.
TEST(Cli, ExportOfAnInvalidFrothSaysSoAndMarksTheProblems) {
  ScratchDir dir("cli_export_invalid");
  const froth::Froth good = froth::test::random_froth(60, 7);
  // Two walls of a bubble bent into it until they cross (as in the contact tests).
  const froth::Froth crossing = froth::test::converging_walls(0.95, 0);
  froth::Froth bulging = good;
  bulging.kappa[3] = 3.0 / norm(bulging.chord(6));  // x = kappa d / 2 = 1.5: beyond a semicircle
  froth::Froth swapped = good;
  std::swap(swapped.he_origin[10], swapped.he_origin[11]);
  froth::write_snapshot(crossing, dir.file("crossing.h5"));
  froth::write_snapshot(bulging, dir.file("bulging.h5"));
  froth::write_snapshot(swapped, dir.file("swapped.h5"));
  for (const std::string name : {"crossing", "bulging"}) {
    const std::string svg = dir.file(name + ".svg");
    const Result r = run("export " + dir.file(name + ".h5") + " --format svg -o " + svg, dir);
    EXPECT_EQ(r.status, 1) << name << ": " << r.err;
    EXPECT_NE(r.err.find("NOT A VALID FROTH"), std::string::npos) << r.err;
    const std::string picture = slurp(svg);
    EXPECT_NE(picture.find("<g id=\"problems\""), std::string::npos) << name;
    EXPECT_NE(picture.find(name == "crossing" ? "data-problem=\"films_cross\"" : "data-problem=\"beyond_semicircle\""),
              std::string::npos) << name;
    EXPECT_NE(picture.find("INVALID FROTH"), std::string::npos) << name;
    const Result v = run("export " + dir.file(name + ".h5") + " --format vtp -o " + dir.file(name + ".vtp"), dir);
    EXPECT_EQ(v.status, 1) << v.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file(name + ".vtp")));
  }
  const Result s = run("export " + dir.file("swapped.h5") + " --format svg -o " + dir.file("swapped.svg"), dir);
  EXPECT_EQ(s.status, 1) << s.err;
  EXPECT_NE(s.err.find("cannot be walked"), std::string::npos) << s.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("swapped.svg")));
  // A valid froth is exported as before, without marks.
  froth::write_snapshot(good, dir.file("good.h5"));
  const Result g = run("export " + dir.file("good.h5") + " --format svg -o " + dir.file("good.svg"), dir);
  EXPECT_EQ(g.status, 0) << g.err;
  EXPECT_EQ(slurp(dir.file("good.svg")).find("problems"), std::string::npos);
}
