// froth movie RUNDIR -o OUT.mp4|OUT.gif: a run's snapshots as a video. Each frame is the SVG
// export of one snapshot (bubbles coloured by sides, the legend with N, mu2, E/E_hex) with t~
// above the legend, made a PNG by rsvg-convert, the frames joined by ffmpeg (H.264 for mp4,
// a palette GIF for gif). The frames go to a folder of its own beside OUT, removed at the end.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include <unistd.h>

#include "app/cli.hpp"
#include "app/run_dir.hpp"
#include "app/scene.hpp"
#include "geometry/errors.hpp"
#include "geometry/io/export.hpp"
#include "geometry/io/snapshot.hpp"
#include "geometry/validate.hpp"

namespace froth::cli {
namespace {

namespace fs = std::filesystem;

fs::path find_program(const std::string& name) {
  for (const char* dir : {"/usr/bin", "/usr/local/bin", "/bin"})
    if (fs::exists(fs::path(dir) / name)) return fs::path(dir) / name;
  return {};
}

}  // namespace

int cmd_movie(const std::vector<std::string>& args) {
  std::string run, out;
  double fps = 4.0;
  int width = 900;
  po::options_description o("movie options");
  o.add_options()
      ("run", po::value<std::string>(&run)->required(), "run directory (its initial.h5, snapshots/, final.h5)")
      ("output,o", po::value<std::string>(&out)->required(), "the video: NAME.mp4 or NAME.gif")
      ("fps", po::value<double>(&fps)->default_value(4.0), "frames (snapshots) per second")
      ("width", po::value<int>(&width)->default_value(900), "pixels across the box in each frame")
      ("force", "overwrite the output if it exists")
      ("help,h", "this help");
  po::variables_map vm;
  if (!parse(args, o, {{"run", 1}}, vm,
             "usage: froth movie RUNDIR -o OUT.mp4|OUT.gif [--fps F] [--width W] [--force]\n"
             "A video of a run from its snapshots, one frame each in time order (the SVG picture:\n"
             "bubbles coloured by side number, N, mu2, E/E_hex, and t~). Needs rsvg-convert\n"
             "(librsvg2-bin) and ffmpeg. More frames: output.snapshot_t_tilde in the scene."))
    return kOk;
  const std::string ext = fs::path(out).extension().string();
  if (ext != ".mp4" && ext != ".gif") throw InputError("-o " + out + ": the video must be NAME.mp4 or NAME.gif");
  if (!(fps > 0.0 && fps <= 120.0)) throw InputError("--fps must be a number in (0, 120]");
  if (width < 64 || width > 8000) throw InputError("--width must be 64 to 8000 pixels");
  if (!fs::is_directory(run)) throw InputError(run + ": not a run directory");
  refuse_overwrite(out, vm.count("force") > 0);
  bool scaled = false;
  const std::vector<RunFrame> frames = run_frames(run, scaled);  // all read and valid first
  const fs::path rsvg = find_program("rsvg-convert"), ffmpeg = find_program("ffmpeg");
  if (rsvg.empty() || ffmpeg.empty())
    throw InputError(std::string("froth movie needs ") + (rsvg.empty() ? "rsvg-convert (librsvg2-bin)" : "ffmpeg") +
                     ": install it (scripts/setup/setup.sh does)");
  // The frames in a folder of this process's own beside OUT (never one that was there).
  const fs::path tmp = fs::path(out).parent_path() /
                       ("." + fs::path(out).filename().string() + ".frames." + std::to_string(getpid()));
  if (!fs::create_directories(tmp)) throw InputError(tmp.string() + " exists: remove it or -o another name");
  struct Cleanup {
    fs::path dir;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } cleanup{tmp};
  for (size_t k = 0; k < frames.size(); ++k) {
    const Froth f = read_snapshot(frames[k].file.string());
    ExportOptions eo;
    eo.svg_width = width;
    std::ostringstream caption;
    caption.precision(4);
    caption << (scaled ? "t~ = " : "t = ") << frames[k].time;
    eo.svg_caption = caption.str();
    char name[32];
    std::snprintf(name, sizeof name, "frame%05zu", k);
    const fs::path svg = tmp / (std::string(name) + ".svg"), png = tmp / (std::string(name) + ".png");
    export_svg(f, svg.string(), eo);
    // A white background: the SVG's is transparent, which video encoders render black.
    if (run_program({rsvg.string(), "--background-color=white", "-o", png.string(), svg.string()}) != 0)
      throw Error("froth movie: rsvg-convert failed on " + svg.string());
  }
  const std::string pattern = (tmp / "frame%05d.png").string(), rate = std::to_string(fps);
  // Even sizes for H.264's 4:2:0 colour.
  std::vector<std::string> cmd = {ffmpeg.string(), "-y", "-loglevel", "error", "-framerate", rate, "-i", pattern};
  const fs::path part = fs::path(out).parent_path() / (fs::path(out).stem().string() + ".part" + ext);
  if (ext == ".mp4")
    cmd.insert(cmd.end(), {"-vf", "scale=trunc(iw/2)*2:trunc(ih/2)*2", "-c:v", "libx264", "-pix_fmt", "yuv420p",
                           "-movflags", "+faststart", part.string()});
  else
    cmd.insert(cmd.end(), {"-vf", "split[a][b];[a]palettegen[p];[b][p]paletteuse", part.string()});
  if (run_program(cmd) != 0) {
    std::error_code ec;
    fs::remove(part, ec);
    throw Error("froth movie: ffmpeg failed making " + out);
  }
  fs::rename(part, out);
  std::cout << "wrote " << out << ": " << frames.size() << " frames, " << (scaled ? "t~ " : "t ") << frames.front().time
            << " to " << frames.back().time << ", " << fps << " per second\n";
  return kOk;
}

}  // namespace froth::cli
