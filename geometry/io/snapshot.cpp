#include "geometry/io/snapshot.hpp"

#include <hdf5.h>

#include <poll.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>
#include <type_traits>
#include <vector>

#include "geometry/errors.hpp"
#include "geometry/io/atomic_file.hpp"

namespace froth {
namespace {

constexpr const char* kFormat = "froth-snapshot";

// Closes an HDF5 id when it leaves scope.
struct Hid {
  hid_t id = -1;
  herr_t (*close)(hid_t) = nullptr;
  Hid(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  ~Hid() {
    if (id >= 0 && close) close(id);
  }
  operator hid_t() const { return id; }
};

// Also keeps libhdf5 from closing files at exit: a file whose close failed (a full disk) stays
// in its tables, and closing it again at exit crashed libhdf5 1.10 (H5F__close_cb). The OS
// closes what is left; every file froth keeps was closed and checked before.
void quiet_hdf5() {
  static const bool once = [] {
    H5dont_atexit();
    // libhdf5 allocates a metadata cache of about 0.5 MB for every file it opens, more than
    // its free lists keep by default (64 KB per list): each open mapped fresh memory and
    // zeroed it. Let the lists keep a few of them (limits in bytes: global, per list).
    H5set_free_list_limits(4 << 20, 2 << 20, 4 << 20, 256 << 10, 16 << 20, 1 << 20);
    return true;
  }();
  (void)once;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

template <class T>
hid_t h5type() {
  if constexpr (std::is_same_v<T, double>) return H5T_IEEE_F64LE;
  else if constexpr (std::is_same_v<T, int32_t>) return H5T_STD_I32LE;
  else return H5T_STD_I64LE;
}
template <class T>
hid_t memtype() {
  if constexpr (std::is_same_v<T, double>) return H5T_NATIVE_DOUBLE;
  else if constexpr (std::is_same_v<T, int32_t>) return H5T_NATIVE_INT32;
  else return H5T_NATIVE_INT64;
}

class Writer {
 public:
  explicit Writer(const std::string& path)
      : path_(path),
        fcpl_(H5Pcreate(H5P_FILE_CREATE), H5Pclose),
        file_(-1, H5Fclose),
        ocpl_(H5Pcreate(H5P_DATASET_CREATE), H5Pclose),
        gcpl_(H5Pcreate(H5P_GROUP_CREATE), H5Pclose) {
    // No modification times in object headers: identical froths give identical bytes.
    H5Pset_obj_track_times(fcpl_, false);  // the root group's header
    H5Pset_obj_track_times(ocpl_, false);
    H5Pset_obj_track_times(gcpl_, false);
    // The 1.8 file format: its superblock and object headers (hence attributes) carry
    // checksums, so a damaged header is refused by libhdf5 instead of parsed (a flipped byte in
    // an attribute header of the original format could crash libhdf5 itself). HDF5 1.8 and
    // later, and h5py, read it.
    Hid fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_V18);
    errno = 0;
    file_.id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl_, fapl);
    if (file_.id < 0) {
      if (errno == 0) throw InputError("cannot create " + path);
      throw_write_error(path, errno, "create");
    }
  }
  hid_t group(const char* name) {
    errno = 0;
    groups_.push_back(H5Gcreate2(file_, name, H5P_DEFAULT, gcpl_, H5P_DEFAULT));
    if (groups_.back() < 0) failed();
    return groups_.back();
  }
  // Closes everything, checking that libhdf5 wrote it all (it writes metadata at close; on a
  // full disk that fails, and libhdf5 keeps the file it could not close: see keep_hdf5_at_exit).
  void finish() {
    errno = 0;
    bool ok = true;
    for (hid_t g : groups_) ok = H5Gclose(g) >= 0 && ok;
    groups_.clear();
    ok = H5Fclose(file_.id) >= 0 && ok;
    file_.id = -1;
    if (!ok) failed();
  }
  ~Writer() {
    for (hid_t g : groups_) H5Gclose(g);
  }
  [[noreturn]] void failed() { throw_write_error(path_, errno); }
  hid_t file() const { return file_; }

  template <class T>
  void dataset(hid_t where, const char* name, const std::vector<T>& v, hsize_t cols = 1) {
    const hsize_t dims[2] = {static_cast<hsize_t>(v.size() / cols), cols};
    Hid space(H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr), H5Sclose);
    errno = 0;
    Hid ds(H5Dcreate2(where, name, h5type<T>(), space, H5P_DEFAULT, ocpl_, H5P_DEFAULT), H5Dclose);
    if (ds < 0 || H5Dwrite(ds, memtype<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) failed();
  }
  template <class T>
  void attribute(hid_t where, const char* name, T value) {
    Hid space(H5Screate(H5S_SCALAR), H5Sclose);
    errno = 0;
    Hid at(H5Acreate2(where, name, h5type<T>(), space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (at < 0 || H5Awrite(at, memtype<T>(), &value) < 0) failed();
  }
  void attribute(hid_t where, const char* name, const std::string& value) {
    Hid type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type, value.empty() ? 1 : value.size());
    H5Tset_strpad(type, H5T_STR_NULLPAD);
    Hid space(H5Screate(H5S_SCALAR), H5Sclose);
    errno = 0;
    Hid at(H5Acreate2(where, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    const std::string padded = value.empty() ? std::string(1, '\0') : value;
    if (at < 0 || H5Awrite(at, type, padded.data()) < 0) failed();
  }

 private:
  std::string path_;
  Hid fcpl_, file_, ocpl_, gcpl_;
  std::vector<hid_t> groups_;
};

class Reader {
 public:
  explicit Reader(const std::string& path) : path_(path), file_(-1, H5Fclose) {
    if (!std::filesystem::exists(path)) throw InputError(path + ": no such file");
    if (H5Fis_hdf5(path.c_str()) <= 0)
      throw InputError(path + ": not an HDF5 file (or truncated): expected a froth snapshot");
    file_.id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file_.id < 0) throw InputError(path + ": cannot open as HDF5 (damaged or truncated file)");
    std::error_code ec;
    file_size_ = static_cast<double>(std::filesystem::file_size(path, ec));
    if (ec) throw InputError(path + ": cannot read its size: " + ec.message());
  }
  hid_t file() const { return file_; }

  bool has_attribute(hid_t where, const char* name) {
    const htri_t e = H5Aexists(where, name);
    if (e < 0) damaged(std::string("cannot read the header holding attribute '") + name + "'");
    return e > 0;
  }

  std::string string_attribute(hid_t where, const char* name) {
    Hid at(H5Aopen(where, name, H5P_DEFAULT), H5Aclose);
    if (at < 0) damaged(std::string("missing attribute '") + name + "'");
    Hid type(H5Aget_type(at), H5Tclose);
    Hid space(H5Aget_space(at), H5Sclose);
    if (H5Sget_simple_extent_npoints(space) != 1)
      damaged(std::string("attribute '") + name + "' is not a single value");
    const H5T_class_t cls = H5Tget_class(type);
    // Numbers (h5py writes a Python int or float as one) are taken as their text.
    if (cls == H5T_INTEGER) {
      long long v = 0;
      if (H5Aread(at, H5T_NATIVE_LLONG, &v) < 0) damaged(std::string("cannot read attribute ") + name);
      return std::to_string(v);
    }
    if (cls == H5T_FLOAT) {
      double v = 0.0;
      if (H5Aread(at, H5T_NATIVE_DOUBLE, &v) < 0) damaged(std::string("cannot read attribute ") + name);
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.17g", v);
      return buf;
    }
    if (cls != H5T_STRING) damaged(std::string("attribute '") + name + "' is not text");
    if (H5Tis_variable_str(type) > 0) {
      // A variable-length string (what h5py writes for a Python str).
      Hid mem(H5Tcopy(H5T_C_S1), H5Tclose);
      H5Tset_size(mem, H5T_VARIABLE);
      H5Tset_cset(mem, H5Tget_cset(type));
      char* text = nullptr;
      if (H5Aread(at, mem, &text) < 0 || text == nullptr)
        damaged(std::string("cannot read attribute ") + name);
      std::string out(text);
      H5free_memory(text);
      return out;
    }
    const size_t size = H5Tget_size(type);
    if (size == 0 || size > (1u << 20)) damaged(std::string("attribute '") + name + "' has an unusable size");
    std::vector<char> buf(size + 1, '\0');
    Hid mem(H5Tcopy(type), H5Tclose);
    if (H5Aread(at, mem, buf.data()) < 0) damaged(std::string("cannot read attribute ") + name);
    return std::string(buf.data());
  }
  template <class T>
  T attribute(hid_t where, const char* name) {
    Hid at(H5Aopen(where, name, H5P_DEFAULT), H5Aclose);
    if (at < 0) damaged(std::string("missing attribute '") + name + "'");
    T v{};
    if (H5Aread(at, memtype<T>(), &v) < 0) damaged(std::string("cannot read attribute ") + name);
    return v;
  }
  template <class T>
  std::vector<T> dataset(const char* name, size_t expected, hsize_t cols = 1) {
    if (H5Lexists(file_, name, H5P_DEFAULT) <= 0) damaged(std::string("missing dataset '") + name + "'");
    Hid ds(H5Dopen2(file_, name, H5P_DEFAULT), H5Dclose);
    if (ds < 0) damaged(std::string("cannot open dataset '") + name + "'");
    Hid space(H5Dget_space(ds), H5Sclose);
    const hssize_t n = H5Sget_simple_extent_npoints(space);
    if (n < 0 || static_cast<size_t>(n) != expected * cols)
      damaged(std::string("dataset '") + name + "' has " + std::to_string(n) + " entries, expected " +
              std::to_string(expected * cols));
    {
      // HDF5 converts between number types silently: ids stored as floats would be truncated.
      Hid type(H5Dget_type(ds), H5Tclose);
      const H5T_class_t cls = H5Tget_class(type);
      if (std::is_integral_v<T> ? cls != H5T_INTEGER : cls != H5T_FLOAT)
        damaged(std::string("dataset '") + name + "' must hold " +
                (std::is_integral_v<T> ? "integers" : "floating-point numbers"));
    }
    {
      // Nothing is allocated for data the file does not hold: a dataset may claim billions of
      // entries in a small file (unwritten chunks read as fill values). Without filters the
      // data must be stored in full; compressed data is bounded by a generous ratio.
      const double bytes = static_cast<double>(expected * cols) * sizeof(T);
      const double stored = static_cast<double>(H5Dget_storage_size(ds));
      Hid dcpl(H5Dget_create_plist(ds), H5Pclose);
      const bool filtered = dcpl >= 0 && H5Pget_nfilters(dcpl) > 0;
      if (stored > file_size_ || (filtered ? bytes > 1000.0 * stored + 65536.0 : stored < bytes))
        damaged(std::string("dataset '") + name + "' claims " + std::to_string(expected * cols) +
                " entries but the file holds " + std::to_string(static_cast<long long>(stored)) +
                " bytes of it");
    }
    std::vector<T> v(expected * cols);
    if (H5Dread(ds, memtype<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
      damaged(std::string("cannot read dataset '") + name + "' (truncated file?)");
    return v;
  }
  size_t length(const char* name) {
    if (H5Lexists(file_, name, H5P_DEFAULT) <= 0) damaged(std::string("missing dataset '") + name + "'");
    Hid ds(H5Dopen2(file_, name, H5P_DEFAULT), H5Dclose);
    if (ds < 0) damaged(std::string("cannot open dataset '") + name + "'");
    Hid space(H5Dget_space(ds), H5Sclose);
    if (H5Sget_simple_extent_ndims(space) != 1) damaged(std::string("dataset '") + name + "' is not a list");
    hsize_t dims[1] = {0};
    if (H5Sget_simple_extent_dims(space, dims, nullptr) < 0)
      damaged(std::string("cannot read dataset '") + name + "'");
    return dims[0];
  }
  [[noreturn]] void damaged(const std::string& what) {
    throw InputError(path_ + ": damaged froth snapshot: " + what);
  }

 private:
  std::string path_;
  Hid file_;
  double file_size_ = 0.0;
};

}  // namespace

namespace {
Froth read_direct(const std::string& path);

bool same_froth(const Froth& a, const Froth& b) {
  return a.box.Lx == b.box.Lx && a.box.Ly == b.box.Ly && a.box.tilt == b.box.tilt &&
         a.strain == b.strain && a.time == b.time &&
         a.next_bubble_id == b.next_bubble_id && a.x == b.x && a.y == b.y &&
         a.vertex_he == b.vertex_he && a.he_origin == b.he_origin && a.he_bubble == b.he_bubble &&
         a.he_next == b.he_next && a.kappa == b.kappa && a.film_fresh_until == b.film_fresh_until &&
         a.bubble_id == b.bubble_id && a.gas == b.gas && a.bubble_he == b.bubble_he &&
         a.bubble_sides_at_ell == b.bubble_sides_at_ell && a.bubble_row_area == b.bubble_row_area &&
         a.row_time == b.row_time && a.meta == b.meta;
}
}  // namespace

void write_snapshot(const Froth& f, const std::string& path, bool verify) {
  quiet_hdf5();
  write_atomically(path, [&](const std::string& tmp) {
    Writer w(tmp);
    const hid_t root = w.file();
    w.attribute(root, "format", std::string(kFormat));
    w.attribute(root, "version", static_cast<int32_t>(kSnapshotVersion));
    w.attribute(root, "Lx", f.box.Lx);
    w.attribute(root, "Ly", f.box.Ly);
    w.attribute(root, "tilt", f.box.tilt);
    w.attribute(root, "strain", f.strain);
    w.attribute(root, "time", f.time);
    w.attribute(root, "row_time", f.row_time);
    w.attribute(root, "next_bubble_id", f.next_bubble_id);
    const int32_t E = f.num_films();
    std::vector<int32_t> tail(E), head(E), left(E), right(E);
    for (int32_t e = 0; e < E; ++e) {
      tail[e] = f.he_origin[2 * e];
      head[e] = f.he_origin[2 * e + 1];
      left[e] = f.he_bubble[2 * e];
      right[e] = f.he_bubble[2 * e + 1];
    }
    const hid_t gv = w.group("vertices");
    w.dataset(gv, "x", f.x);
    w.dataset(gv, "y", f.y);
    w.dataset(gv, "halfedges", f.vertex_he, 3);
    const hid_t gf = w.group("films");
    w.dataset(gf, "tail", tail);
    w.dataset(gf, "head", head);
    w.dataset(gf, "left", left);
    w.dataset(gf, "right", right);
    w.dataset(gf, "kappa", f.kappa);
    w.dataset(gf, "fresh_until", f.film_fresh_until);
    const hid_t gh = w.group("halfedges");
    w.dataset(gh, "next", f.he_next);
    const hid_t gb = w.group("bubbles");
    w.dataset(gb, "id", f.bubble_id);
    w.dataset(gb, "gas", f.gas);
    w.dataset(gb, "first_halfedge", f.bubble_he);
    w.dataset(gb, "sides_at_ell", f.bubble_sides_at_ell);
    w.dataset(gb, "row_area", f.bubble_row_area);
    const hid_t gp = w.group("parameters");
    for (const auto& [k, v] : f.meta) w.attribute(gp, k.c_str(), v);
    w.finish();
    if (verify) {
      bool same = false;
      try {
        same = same_froth(read_direct(tmp), f);
      } catch (const Error&) {
      }
      if (!same)
        throw ResourceError("cannot write " + path + ": it did not read back as written (disk "
                            "trouble?); the file it was to replace is kept");
    }
  });
}

namespace {

herr_t collect_attribute_name(hid_t, const char* name, const H5A_info_t*, void* out) {
  static_cast<std::vector<std::string>*>(out)->emplace_back(name);
  return 0;
}

}  // namespace

namespace {

// Whether the file starts with a superblock of version 2 or later (HDF5 1.8 format): its
// metadata carries checksums that libhdf5 verifies.
bool checksummed(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char b[9] = {};
  if (!in.read(b, 9)) return false;
  return std::memcmp(b, "\x89HDF\r\n\x1a\n", 8) == 0 && static_cast<unsigned char>(b[8]) >= 2;
}


// Files of HDF5's original format (what h5py writes by default) carry no checksums, and a
// damaged object header can crash or hang libhdf5 itself. Such a file is read once in a child
// process first: if libhdf5 dies there, or takes far longer than the file's size allows, the
// user gets a message instead of a crash. (A child that ends for any other reason, or no child
// at all, leaves the reading to the real read, which reports its own errors.)
void probe_in_child(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) return;
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return;
  if (pid == 0) {
    try {
      read_direct(path);
    } catch (...) {
    }
    _exit(0);
  }
  // 30 s, and 1 s more per 20 MB: reading runs at hundreds of MB/s here.
  const double limit_s = 30.0 + static_cast<double>(size) / 20e6;
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed_s = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  // Wait on a pidfd where the kernel has them (woken the moment the child ends), else poll
  // waitpid with growing pauses.
#ifdef SYS_pidfd_open
  const int pidfd = static_cast<int>(syscall(SYS_pidfd_open, pid, 0));
#else
  const int pidfd = -1;
#endif
  int status = 0;
  for (auto pause = std::chrono::microseconds(200);;) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) {
      if (pidfd >= 0) close(pidfd);
      return;
    }
    if (elapsed_s() > limit_s) {
      kill(pid, SIGKILL);
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      if (pidfd >= 0) close(pidfd);
      throw InputError(path + ": damaged HDF5 file: libhdf5 did not finish reading it in " +
                       std::to_string(static_cast<int>(limit_s)) + " s");
    }
    if (pidfd >= 0) {
      pollfd p{pidfd, POLLIN, 0};
      poll(&p, 1, static_cast<int>(1000 * (limit_s - elapsed_s())) + 1);
    } else {
      std::this_thread::sleep_for(pause);
      pause = std::min(pause * 2, std::chrono::microseconds(20000));
    }
  }
  if (pidfd >= 0) close(pidfd);
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    if (sig == SIGINT || sig == SIGTERM || sig == SIGHUP || sig == SIGKILL) return;  // stopped, not crashed
    throw InputError(path + ": damaged HDF5 file: libhdf5 crashed reading it (" + strsignal(sig) +
                     "). Files in HDF5's original format have no checksums to catch damage; "
                     "files froth writes have them");
  }
}

}  // namespace

Froth read_snapshot(const std::string& path) {
  quiet_hdf5();
  if (std::filesystem::is_regular_file(path) && !checksummed(path)) probe_in_child(path);
  return read_direct(path);
}

namespace {

Froth read_direct(const std::string& path) {
  Reader r(path);
  const hid_t root = r.file();
  if (!r.has_attribute(root, "format") || r.string_attribute(root, "format") != kFormat)
    throw InputError(path + ": an HDF5 file but not a froth snapshot (no 'format' attribute "
                     "equal to \"froth-snapshot\")");
  const int32_t version = r.attribute<int32_t>(root, "version");
  if (version < 1 || version > kSnapshotVersion)
    throw InputError(path + ": froth snapshot format version " + std::to_string(version) +
                     " is not supported (this froth reads versions 1 to " +
                     std::to_string(kSnapshotVersion) + ")");
  Froth f;
  f.box.Lx = r.attribute<double>(root, "Lx");
  f.box.Ly = r.attribute<double>(root, "Ly");
  if (version >= 2) {
    f.box.tilt = r.attribute<double>(root, "tilt");
    f.strain = r.attribute<double>(root, "strain");
  }
  f.time = r.attribute<double>(root, "time");
  f.next_bubble_id = r.attribute<int64_t>(root, "next_bubble_id");
  const size_t V = r.length("vertices/x"), E = r.length("films/kappa"), F = r.length("bubbles/gas");
  // A froth on the torus has three films at every vertex, so 2E = 3V, and Euler's formula
  // V - E + F = 0 gives F = V / 2. Ids are 32-bit: 3V half-edge slots must fit.
  if (V == 0 || V % 2 != 0 || 2 * E != 3 * V || 2 * F != V)
    r.damaged(std::to_string(V) + " vertices, " + std::to_string(E) + " films and " +
              std::to_string(F) + " bubbles: a periodic froth has 3V/2 films and V/2 bubbles");
  if (V > (size_t{1} << 31) / 3) r.damaged(std::to_string(V) + " vertices is more than froth can index");
  f.x = r.dataset<double>("vertices/x", V);
  f.y = r.dataset<double>("vertices/y", V);
  f.vertex_he = r.dataset<int32_t>("vertices/halfedges", V, 3);
  const auto tail = r.dataset<int32_t>("films/tail", E), head = r.dataset<int32_t>("films/head", E),
             left = r.dataset<int32_t>("films/left", E), right = r.dataset<int32_t>("films/right", E);
  f.kappa = r.dataset<double>("films/kappa", E);
  f.he_next = r.dataset<int32_t>("halfedges/next", 2 * E);
  f.bubble_id = r.dataset<int64_t>("bubbles/id", F);
  f.gas = r.dataset<double>("bubbles/gas", F);
  f.bubble_he = r.dataset<int32_t>("bubbles/first_halfedge", F);
  f.film_fresh_until = r.dataset<double>("films/fresh_until", E);
  f.bubble_sides_at_ell = r.dataset<int32_t>("bubbles/sides_at_ell", F);
  if (version >= 3) {
    f.row_time = r.attribute<double>(root, "row_time");
    f.bubble_row_area = r.dataset<double>("bubbles/row_area", F);
    if (!std::isfinite(f.row_time) || f.row_time < -1.0) r.damaged("row_time must be finite, -1 for none");
    for (double a : f.bubble_row_area)
      if (!std::isfinite(a) || a < 0.0) r.damaged("bubbles/row_area must hold finite areas, 0 for none");
  } else {
    f.bubble_row_area.assign(F, 0.0);  // nothing tracked
  }
  f.he_origin.resize(2 * E);
  f.he_bubble.resize(2 * E);
  for (size_t e = 0; e < E; ++e) {
    f.he_origin[2 * e] = tail[e];
    f.he_origin[2 * e + 1] = head[e];
    f.he_bubble[2 * e] = left[e];
    f.he_bubble[2 * e + 1] = right[e];
  }
  // Ids must point at existing elements before anything follows them.
  auto check_range = [&](const std::vector<int32_t>& v, size_t n, const char* what) {
    for (int32_t i : v)
      if (i < 0 || static_cast<size_t>(i) >= n) r.damaged(std::string(what) + " holds an id out of range");
  };
  check_range(tail, V, "films/tail");
  check_range(head, V, "films/head");
  check_range(left, F, "films/left");
  check_range(right, F, "films/right");
  check_range(f.vertex_he, 2 * E, "vertices/halfedges");
  check_range(f.he_next, 2 * E, "halfedges/next");
  check_range(f.bubble_he, 2 * E, "bubbles/first_halfedge");
  if (!(f.box.Lx > 0.0 && f.box.Ly > 0.0)) r.damaged("box sides must be positive");
  if (!std::isfinite(f.box.tilt) || !f.box.is_reduced() || !std::isfinite(f.strain))
    r.damaged("the box's tilt must be finite and at most Lx/2 in size, the strain finite");
  if (H5Lexists(root, "parameters", H5P_DEFAULT) > 0) {
    Hid gp(H5Gopen2(root, "parameters", H5P_DEFAULT), H5Gclose);
    std::vector<std::string> names;
    hsize_t idx = 0;
    H5Aiterate2(gp, H5_INDEX_NAME, H5_ITER_INC, &idx, collect_attribute_name, &names);
    for (const std::string& n : names) f.meta[n] = r.string_attribute(gp, n.c_str());
  }
  return f;
}

}  // namespace

}  // namespace froth
