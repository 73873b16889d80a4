// HDF5 snapshots: lossless round trip (byte-identical re-write), readable by h5py, and clear
// errors for missing, truncated, foreign and damaged files.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstdlib>
#include <initializer_list>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "geometry/errors.hpp"
#include "geometry/io/snapshot.hpp"
#include "geometry/shear.hpp"
#include "support.hpp"

using namespace froth;
using froth::test::ScratchDir;

namespace {

std::string bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string error_of(const std::string& path) {
  try {
    read_snapshot(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A snapshot made into one of an older format version: the root attributes and the datasets
// that version did not have removed, its version number written.
void as_older_version(const std::string& path, int32_t version, std::initializer_list<const char*> attributes,
                      std::initializer_list<const char*> datasets) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  for (const char* a : attributes) H5Adelete(file, a);
  for (const char* d : datasets) H5Ldelete(file, d, H5P_DEFAULT);
  const hid_t a = H5Aopen(file, "version", H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_INT32, &version);
  H5Aclose(a);
  H5Fclose(file);
}

}  // namespace

TEST(Snapshot, RoundTripIsLossless) {
  ScratchDir dir("snap_rt");
  Froth f = test::random_froth(500, 21, 1);
  test::curve_films(f, 0.2, 3);
  f.time = 123.456789012345678;
  f.meta["note"] = "round trip";
  f.row_time = 120.0625;
  for (int32_t b = 0; b < f.num_bubbles(); b += 2) f.bubble_row_area[b] = bubble_area(f, b) * (1.0 + 1e-9 * b);
  write_snapshot(f, dir.file("a.h5"));
  const Froth g = read_snapshot(dir.file("a.h5"));
  EXPECT_EQ(g.box.Lx, f.box.Lx);
  EXPECT_EQ(g.time, f.time);
  EXPECT_EQ(g.x, f.x);
  EXPECT_EQ(g.y, f.y);
  EXPECT_EQ(g.vertex_he, f.vertex_he);
  EXPECT_EQ(g.he_origin, f.he_origin);
  EXPECT_EQ(g.he_next, f.he_next);
  EXPECT_EQ(g.he_bubble, f.he_bubble);
  EXPECT_EQ(g.kappa, f.kappa);
  EXPECT_EQ(g.gas, f.gas);
  EXPECT_EQ(g.bubble_he, f.bubble_he);
  EXPECT_EQ(g.bubble_id, f.bubble_id);
  EXPECT_EQ(g.next_bubble_id, f.next_bubble_id);
  EXPECT_EQ(g.row_time, f.row_time);
  EXPECT_EQ(g.bubble_row_area, f.bubble_row_area);
  EXPECT_EQ(g.meta, f.meta);
  write_snapshot(g, dir.file("b.h5"));
  EXPECT_EQ(bytes(dir.file("a.h5")), bytes(dir.file("b.h5")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("a.h5.tmp")));
}

TEST(Snapshot, ReadableWithH5pyAlone) {
  ScratchDir dir("snap_py");
  const Froth f = test::random_froth(100, 2);
  const std::string file = dir.file("f.h5");
  write_snapshot(f, file);
  const std::string script = dir.file("read.py");
  std::ofstream(script) << "import h5py, sys\n"
                           "f = h5py.File(sys.argv[1], 'r')\n"
                           "assert f.attrs['format'] == b'froth-snapshot' or f.attrs['format'] == 'froth-snapshot'\n"
                           "assert f['films/kappa'].shape == (300,)\n"
                           "assert f['vertices/halfedges'].shape == (200, 3)\n"
                           "assert len(f['bubbles/gas']) == 100\n"
                           "assert abs(sum(f['bubbles/gas'][:]) - f.attrs['Lx'] * f.attrs['Ly']) < 1e-6\n";
  const std::string cmd = "/usr/bin/python3 " + script + " " + file;
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

TEST(Snapshot, MissingFileIsNamed) {
  EXPECT_NE(error_of("/nonexistent/froth.h5").find("no such file"), std::string::npos);
}

TEST(Snapshot, TruncatedFileIsRefused) {
  ScratchDir dir("snap_trunc");
  write_snapshot(test::random_froth(200, 1), dir.file("f.h5"));
  const std::string all = bytes(dir.file("f.h5"));
  for (size_t keep : {all.size() / 2, all.size() - 100, size_t{10}}) {
    std::ofstream(dir.file("t.h5"), std::ios::binary) << all.substr(0, keep);
    const std::string msg = error_of(dir.file("t.h5"));
    EXPECT_FALSE(msg.empty()) << "truncated to " << keep << " bytes was accepted";
  }
}

TEST(Snapshot, ForeignFilesAreRefused) {
  ScratchDir dir("snap_foreign");
  std::ofstream(dir.file("text.h5")) << "this is not HDF5\n";
  EXPECT_NE(error_of(dir.file("text.h5")).find("not an HDF5 file"), std::string::npos);
  // A valid HDF5 file that is not a froth snapshot.
  const hid_t file = H5Fcreate(dir.file("other.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hsize_t n = 4;
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t ds = H5Dcreate2(file, "data", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dclose(ds);
  H5Sclose(space);
  H5Fclose(file);
  EXPECT_NE(error_of(dir.file("other.h5")).find("not a froth snapshot"), std::string::npos);
}

TEST(Snapshot, DamagedSnapshotNamesWhatIsWrong) {
  ScratchDir dir("snap_damaged");
  write_snapshot(test::random_froth(100, 1), dir.file("f.h5"));
  {
    const hid_t file = H5Fopen(dir.file("f.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    H5Ldelete(file, "films/kappa", H5P_DEFAULT);
    H5Fclose(file);
  }
  EXPECT_NE(error_of(dir.file("f.h5")).find("films/kappa"), std::string::npos);
  write_snapshot(test::random_froth(100, 1), dir.file("g.h5"));
  {
    // Overwrite a film's tail with an id that does not exist.
    const hid_t file = H5Fopen(dir.file("g.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t ds = H5Dopen2(file, "films/tail", H5P_DEFAULT);
    std::vector<int32_t> tail(300);
    H5Dread(ds, H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, tail.data());
    tail[17] = 999999;
    H5Dwrite(ds, H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, tail.data());
    H5Dclose(ds);
    H5Fclose(file);
  }
  EXPECT_NE(error_of(dir.file("g.h5")).find("out of range"), std::string::npos);
}

// Issue 12, cases 5 and 10b: h5py rewrites string attributes as variable-length strings and
// writes Python numbers as numbers. Both layouts read correctly: the format is recognised,
// parameters come back as their text, not as pointer bytes and not refused.
TEST(Snapshot, AShearedFrothKeepsItsTiltAndAVersionOneFileReadsUntilted) {
  ScratchDir dir("snap_tilt");
  Froth f = test::random_froth(100, 4);
  shear_affinely(f, 0.7);  // past the reduction of a square box: tilt -0.3 Lx
  write_snapshot(f, dir.file("s.h5"));
  const Froth g = read_snapshot(dir.file("s.h5"));
  EXPECT_EQ(g.box.tilt, f.box.tilt);
  EXPECT_EQ(g.strain, f.strain);
  EXPECT_EQ(g.x, f.x);
  // Version 1 (before the sheared box): no tilt, no strain.
  Froth u = test::random_froth(100, 4);
  write_snapshot(u, dir.file("v1.h5"));
  as_older_version(dir.file("v1.h5"), 1, {"tilt", "strain", "row_time"}, {"bubbles/row_area"});
  const Froth v = read_snapshot(dir.file("v1.h5"));
  EXPECT_EQ(v.box.tilt, 0.0);
  EXPECT_EQ(v.strain, 0.0);
  EXPECT_EQ(v.x, u.x);
  // A file of version 2 or later without its tilt is damaged, and says so.
  write_snapshot(u, dir.file("v2.h5"));
  {
    const hid_t file = H5Fopen(dir.file("v2.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    H5Adelete(file, "tilt");
    H5Fclose(file);
  }
  EXPECT_THROW(read_snapshot(dir.file("v2.h5")), InputError);
}

// Version 3 added the areas tracked from the last series row (structure.csv's dadt_track):
// a version-2 file reads with none tracked, and a damaged row_area is refused by name.
TEST(Snapshot, AVersionTwoFileReadsWithNoBubbleTrackedAndBadTrackedAreasAreRefused) {
  ScratchDir dir("snap_v2");
  Froth u = test::random_froth(100, 4);
  u.row_time = 5.0;
  u.bubble_row_area.assign(u.num_bubbles(), 1.0);
  write_snapshot(u, dir.file("v2.h5"));
  as_older_version(dir.file("v2.h5"), 2, {"row_time"}, {"bubbles/row_area"});
  const Froth v = read_snapshot(dir.file("v2.h5"));
  EXPECT_EQ(v.row_time, -1.0);
  EXPECT_EQ(v.bubble_row_area, std::vector<double>(u.num_bubbles(), 0.0));
  EXPECT_EQ(v.x, u.x);
  for (double bad : {-1.0, std::nan("")}) {
    u.bubble_row_area[3] = bad;
    write_snapshot(u, dir.file("bad.h5"));
    try {
      read_snapshot(dir.file("bad.h5"));
      ADD_FAILURE() << "a row area of " << bad << " was read";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("bubbles/row_area"), std::string::npos) << e.what();
    }
  }
}

TEST(Snapshot, VariableLengthStringsAndNumericParametersRead) {
  ScratchDir dir("snap_vlen");
  Froth f0 = test::random_froth(50, 2);
  write_snapshot(f0, dir.file("f.h5"));
  {
    const hid_t file = H5Fopen(dir.file("f.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t str = H5Tcopy(H5T_C_S1);
    H5Tset_size(str, H5T_VARIABLE);
    H5Tset_cset(str, H5T_CSET_UTF8);
    const hid_t scalar = H5Screate(H5S_SCALAR);
    auto put_text = [&](hid_t where, const char* name, const char* text) {
      if (H5Aexists(where, name) > 0) H5Adelete(where, name);
      const hid_t at = H5Acreate2(where, name, str, scalar, H5P_DEFAULT, H5P_DEFAULT);
      H5Awrite(at, str, &text);
      H5Aclose(at);
    };
    put_text(file, "format", "froth-snapshot");
    const hid_t gp = H5Gopen2(file, "parameters", H5P_DEFAULT);
    put_text(gp, "note", "edited with h5py");
    const long long seven = 7;
    const hid_t ia = H5Acreate2(gp, "count", H5T_STD_I64LE, scalar, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(ia, H5T_NATIVE_LLONG, &seven);
    H5Aclose(ia);
    const double half = 0.5;
    const hid_t fa = H5Acreate2(gp, "ratio", H5T_IEEE_F64LE, scalar, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(fa, H5T_NATIVE_DOUBLE, &half);
    H5Aclose(fa);
    H5Gclose(gp);
    H5Sclose(scalar);
    H5Tclose(str);
    H5Fclose(file);
  }
  const Froth f = read_snapshot(dir.file("f.h5"));
  EXPECT_EQ(f.meta.at("note"), "edited with h5py");
  EXPECT_EQ(f.meta.at("count"), "7");
  EXPECT_EQ(f.meta.at("ratio"), "0.5");
  EXPECT_EQ(f.x, f0.x);
}

// Issue 12, case 4: ids stored as float64 with non-integer values are refused, not truncated.
TEST(Snapshot, IdsStoredAsFloatsAreRefused) {
  ScratchDir dir("snap_float_ids");
  const Froth f = test::random_froth(50, 3);
  write_snapshot(f, dir.file("f.h5"));
  {
    const hid_t file = H5Fopen(dir.file("f.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hsize_t n = static_cast<hsize_t>(f.num_films());
    std::vector<double> tail(n);
    for (hsize_t k = 0; k < n; ++k) tail[k] = f.he_origin[2 * k] + 0.25;
    H5Ldelete(file, "films/tail", H5P_DEFAULT);
    const hid_t space = H5Screate_simple(1, &n, nullptr);
    const hid_t ds = H5Dcreate2(file, "films/tail", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, tail.data());
    H5Dclose(ds);
    H5Sclose(space);
    H5Fclose(file);
  }
  const std::string err = error_of(dir.file("f.h5"));
  EXPECT_NE(err.find("films/tail"), std::string::npos) << err;
  EXPECT_NE(err.find("integers"), std::string::npos) << err;
}

namespace {

// Replaces dataset `name` of an open file by a chunked one that claims n entries of `type`
// and holds none (the chunks are never written: they would read as fill values).
void claim_unwritten(hid_t file, const char* name, hsize_t n, hid_t type, int rank = 1) {
  H5Ldelete(file, name, H5P_DEFAULT);
  const hsize_t dims[2] = {n, 3}, chunk[2] = {1024, 3};
  const hid_t space = H5Screate_simple(rank, dims, nullptr);
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(dcpl, rank, chunk);
  const hid_t ds = H5Dcreate2(file, name, type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  H5Dclose(ds);
  H5Pclose(dcpl);
  H5Sclose(space);
}

}  // namespace

// Issue 12, case 2: sizes are checked before anything is allocated. A froth whose datasets all
// claim 3e8 vertices (a 60 KB file, 8 GB to read) is refused by what the file really holds; a
// single dataset claiming 4e9 entries is refused by the counts a periodic froth must have.
TEST(Snapshot, ClaimedSizesAreBoundedBeforeAllocating) {
  ScratchDir dir("snap_claims");
  write_snapshot(test::random_froth(50, 4), dir.file("f.h5"));
  {
    const hid_t file = H5Fopen(dir.file("f.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hsize_t V = 300'000'000, E = 3 * V / 2, F = V / 2;
    claim_unwritten(file, "vertices/x", V, H5T_IEEE_F64LE);
    claim_unwritten(file, "vertices/y", V, H5T_IEEE_F64LE);
    claim_unwritten(file, "vertices/halfedges", V, H5T_STD_I32LE, 2);
    for (const char* n : {"films/tail", "films/head", "films/left", "films/right"})
      claim_unwritten(file, n, E, H5T_STD_I32LE);
    claim_unwritten(file, "films/kappa", E, H5T_IEEE_F64LE);
    claim_unwritten(file, "films/fresh_until", E, H5T_IEEE_F64LE);
    claim_unwritten(file, "halfedges/next", 2 * E, H5T_STD_I32LE);
    claim_unwritten(file, "bubbles/id", F, H5T_STD_I64LE);
    claim_unwritten(file, "bubbles/gas", F, H5T_IEEE_F64LE);
    claim_unwritten(file, "bubbles/first_halfedge", F, H5T_STD_I32LE);
    claim_unwritten(file, "bubbles/sides_at_ell", F, H5T_STD_I32LE);
    claim_unwritten(file, "bubbles/row_area", F, H5T_IEEE_F64LE);
    H5Fclose(file);
  }
  EXPECT_LT(std::filesystem::file_size(dir.file("f.h5")), 200'000u);
  std::string err = error_of(dir.file("f.h5"));
  EXPECT_NE(err.find("vertices/x"), std::string::npos) << err;
  EXPECT_NE(err.find("claims 300000000 entries"), std::string::npos) << err;

  write_snapshot(test::random_froth(50, 4), dir.file("g.h5"));
  {
    const hid_t file = H5Fopen(dir.file("g.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    claim_unwritten(file, "films/kappa", 4'000'000'000ull, H5T_IEEE_F64LE);
    H5Fclose(file);
  }
  err = error_of(dir.file("g.h5"));
  EXPECT_NE(err.find("a periodic froth has 3V/2 films"), std::string::npos) << err;

  write_snapshot(test::random_froth(50, 4), dir.file("h.h5"));
  {
    // A dataset of rank 3 where a list belongs (its shape used to be read into 2 slots).
    const hid_t file = H5Fopen(dir.file("h.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    H5Ldelete(file, "bubbles/gas", H5P_DEFAULT);
    const hsize_t dims[3] = {5, 5, 2};
    const hid_t space = H5Screate_simple(3, dims, nullptr);
    H5Dclose(H5Dcreate2(file, "bubbles/gas", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    H5Sclose(space);
    H5Fclose(file);
  }
  err = error_of(dir.file("h.h5"));
  EXPECT_NE(err.find("bubbles/gas"), std::string::npos) << err;
}
