// Bits pictures and charts (viz/bits_picture.h, viz/charts.h): the PNG has
// the size asked for, is not blank, and shows the colours it promises.
// Picture* and Chart* need a display (ctest runs them as viz_pictures under
// xvfb-run -a) and skip, saying why, without one; NoDisplay* runs with
// DISPLAY unset (ctest's viz_no_display) and checks that the run still
// writes the .vtp and says why the picture is missing.
#include <gtest/gtest.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include "tests/fit/fit_test_util.h"
#include "tests/viz/viz_test_util.h"
#include "tools/plot_command.h"
#include "tools/run_charts.h"
#include "viz/bits_picture.h"
#include "viz/charts.h"
#include "viz/display.h"

namespace vpsim {
namespace {

using testing_viz::BundledBunny;
using testing_viz::SmallRun;
using testing_viz::TempPath;

#define SKIP_WITHOUT_DISPLAY()                    \
  do {                                            \
    std::string why;                              \
    if (!viz::DisplayAvailable(&why))             \
      GTEST_SKIP() << viz::NoDisplayMessage(why); \
  } while (0)

struct Png {
  int width = 0, height = 0, components = 0;
  std::vector<unsigned char> rgb;  // row by row, bottom row first (VTK's)
  const unsigned char* at(int x, int y) const {
    return &rgb[size_t(components) * (size_t(y) * size_t(width) + size_t(x))];
  }
};

Png ReadPng(const std::string& path) {
  Png png;
  vtkNew<vtkPNGReader> reader;
  EXPECT_TRUE(reader->CanReadFile(path.c_str())) << path;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  int dims[3];
  image->GetDimensions(dims);
  png.width = dims[0];
  png.height = dims[1];
  png.components = image->GetNumberOfScalarComponents();
  const auto* p = static_cast<const unsigned char*>(image->GetScalarPointer());
  png.rgb.assign(
      p, p + size_t(png.components) * size_t(dims[0]) * size_t(dims[1]));
  return png;
}

// Pixels that differ from the top-left one (the background).
size_t NonBackground(const Png& png) {
  const unsigned char* bg = png.at(0, png.height - 1);
  size_t n = 0;
  for (int y = 0; y < png.height; ++y) {
    for (int x = 0; x < png.width; ++x) {
      const unsigned char* p = png.at(x, y);
      if (p[0] != bg[0] || p[1] != bg[1] || p[2] != bg[2]) ++n;
    }
  }
  return n;
}

TEST(Picture, BitsPictureHasTheSizeAndTheBitsColours) {
  SKIP_WITHOUT_DISPLAY();
  // A quarter orbit (frame 1 of 4) sees the bunny from its side, where both
  // its near (more bits) and its far (fewer bits) parts are in view.
  RunOptions o = SmallRun();
  o.frames = 4;
  o.picture_frame = 1;
  o.out_dir = TempPath("picture_run");
  std::filesystem::remove_all(o.out_dir);
  RunResult r;
  const Status s = vpsim::Run(o, &r);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_TRUE(r.picture_message.empty()) << r.picture_message;
  const std::string png_path = o.out_dir + "/frame_1_bits.png";
  ASSERT_TRUE(std::filesystem::exists(png_path));
  EXPECT_TRUE(std::filesystem::exists(o.out_dir + "/frame_1.vtp"));
  const Png png = ReadPng(png_path);
  ASSERT_EQ(png.width, 256);
  ASSERT_EQ(png.height, 256);
  ASSERT_GE(png.components, 3);
  // The background is white; the mesh covers a good part of the view (its
  // bounding sphere fills it at distance scale 1).
  const unsigned char* bg = png.at(0, png.height - 1);
  EXPECT_EQ(bg[0], 255);
  EXPECT_EQ(bg[1], 255);
  EXPECT_EQ(bg[2], 255);
  EXPECT_GT(NonBackground(png), size_t(256 * 256 / 20));

  // The fewest and the most bits of the frame both appear: a blue-dominant
  // and a red-dominant pixel (the table's ends, shaded by the headlight).
  int lo = 32, hi = 0;
  for (float b : r.vertex_data.bits) {
    if (std::isnan(b)) continue;
    lo = std::min(lo, int(b));
    hi = std::max(hi, int(b));
  }
  ASSERT_LT(lo, hi) << "the frame has one width: nothing to tell apart";
  bool blue = false, red = false;
  for (int y = 0; y < png.height; ++y) {
    for (int x = 0; x < png.width * 3 / 4; ++x) {  // left of the colour bar
      const unsigned char* p = png.at(x, y);
      blue |= p[2] > 2 * std::max(p[0], p[1]) && p[2] > 60;
      red |= p[0] > 2 * std::max(p[1], p[2]) && p[0] > 60;
    }
  }
  EXPECT_TRUE(blue) << "no vertex drawn at the fewest bits (" << lo << ")";
  EXPECT_TRUE(red) << "no vertex drawn at the most bits (" << hi << ")";
}

TEST(Picture, SameInputSamePixels) {
  SKIP_WITHOUT_DISPLAY();
  RunResult r;
  ASSERT_TRUE(vpsim::Run(SmallRun(), &r).ok());
  const Mesh mesh = BundledBunny();
  const viz::MeshView view{mesh.positions.data(), mesh.vertex_count(),
                           mesh.indices.data(), mesh.indices.size()};
  const std::string a = TempPath("a.png"), b = TempPath("b.png");
  ASSERT_TRUE(
      viz::RenderBitsPicture(view, r.vertex_data, r.vertex_camera, {}, a).ok());
  ASSERT_TRUE(
      viz::RenderBitsPicture(view, r.vertex_data, r.vertex_camera, {}, b).ok());
  EXPECT_EQ(ReadPng(a).rgb, ReadPng(b).rgb);
}

TEST(Picture, BadArgumentsAreErrorsNamingThem) {
  RunResult r;
  ASSERT_TRUE(vpsim::Run(SmallRun(), &r).ok());
  const Mesh mesh = BundledBunny();
  const viz::MeshView view{mesh.positions.data(), mesh.vertex_count(),
                           mesh.indices.data(), mesh.indices.size()};
  viz::PictureOptions options;
  options.width = 512;
  options.height = 256;
  Status s = viz::RenderBitsPicture(view, r.vertex_data, r.vertex_camera,
                                    options, TempPath("x.png"));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("size 512x256 does not have the frustum's aspect"),
            std::string::npos)
      << s.message();
  options = {};
  options.bits_min = 12;
  options.bits_max = 8;
  s = viz::RenderBitsPicture(view, r.vertex_data, r.vertex_camera, options,
                             TempPath("x.png"));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("bits range [12, 8]"), std::string::npos)
      << s.message();
  viz::FrameCamera ortho = r.vertex_camera;
  ortho.projection[11] = 0;
  ortho.projection[15] = 1;
  s = viz::RenderBitsPicture(view, r.vertex_data, ortho, {}, TempPath("x.png"));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("not a perspective frustum"), std::string::npos)
      << s.message();
}

TEST(Chart, FrameChartsOfARun) {
  SKIP_WITHOUT_DISPLAY();
  RunOptions o = SmallRun();
  o.out_dir = TempPath("chart_run");
  o.charts = true;
  std::filesystem::remove_all(o.out_dir);
  RunResult r;
  const Status s = vpsim::Run(o, &r);
  ASSERT_TRUE(s.ok()) << s.message();
  for (const char* name :
       {"bus_bytes.png", "lane_occupancy.png", "cycles.png"}) {
    SCOPED_TRACE(name);
    const Png png = ReadPng(o.out_dir + "/" + name);
    EXPECT_EQ(png.width, 900);
    EXPECT_EQ(png.height, 560);
    EXPECT_GT(NonBackground(png), size_t(2000));
  }
  // The same charts from the run's frames.csv: the CSV holds the same series.
  viz::FrameSeries from_csv;
  ASSERT_TRUE(viz::ReadFramesCsv(o.out_dir + "/frames.csv", &from_csv).ok());
  const viz::FrameSeries from_run = FrameSeriesOf(r);
  EXPECT_EQ(from_csv.bus_bytes, from_run.bus_bytes);
  EXPECT_EQ(from_csv.frame_cycles, from_run.frame_cycles);
  EXPECT_EQ(from_csv.float32_frame_cycles, from_run.float32_frame_cycles);
}

TEST(Chart, ErrorTimeChartFromCsv) {
  SKIP_WITHOUT_DISPLAY();
  const std::string csv = TempPath("error_time.csv");
  {
    std::ofstream out(csv);
    out << "label,seconds,error,extra\napproximate,0.002,0.5,x\ncycle,0.02,0.5,"
           "y\n"
           "approximate,0.003,0.12,z\n";
  }
  PlotOptions o;
  o.what = "error-time";
  o.input = csv;
  o.out = TempPath("error_time.png");
  PlotResult result;
  const Status s = Plot(o, &result);
  ASSERT_TRUE(s.ok()) << s.message();
  const Png png = ReadPng(o.out);
  EXPECT_EQ(png.width, 900);
  EXPECT_GT(NonBackground(png), size_t(2000));
}

// vpsim plot fidelity with a model: the three levels measured, both charts
// drawn, the CSV beside them.
TEST(Chart, FidelityLevelsWithTheFittedLevel) {
  SKIP_WITHOUT_DISPLAY();
  const std::string model = WriteInitialModelFile(TempPath("fit.json"));
  PlotOptions o;
  o.what = "fidelity";
  o.levels.frames = 2;
  o.levels.tolerances = {1, 4};
  o.levels.model = model;
  o.out = TempPath("fidelity");
  PlotResult result;
  const Status s = Plot(o, &result);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_TRUE(result.picture_message.empty()) << result.picture_message;
  ASSERT_EQ(result.levels.size(), 6u);
  EXPECT_EQ(result.written,
            (std::vector<std::string>{o.out + "/fidelity_levels.csv",
                                      o.out + "/cycle_error_time.png",
                                      o.out + "/screen_error_time.png"}));
  for (const char* name : {"/cycle_error_time.png", "/screen_error_time.png"}) {
    const Png png = ReadPng(o.out + name);
    EXPECT_EQ(png.width, 900) << name;
    EXPECT_GT(NonBackground(png), size_t(2000)) << name;
  }
}

TEST(ChartCsv, MalformedInputNamesFileLineAndColumn) {
  const std::string csv = TempPath("bad.csv");
  std::vector<viz::ErrorTimePoint> points;
  { std::ofstream(csv) << "label,seconds,err\n"; }
  Status s = viz::ReadErrorTimeCsv(csv, &points);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(
      s.message().find(csv + ":1: the header must start label,seconds,error"),
      std::string::npos)
      << s.message();
  { std::ofstream(csv) << "label,seconds,error\na,0.1,0.2\nb,fast,0.2\n"; }
  s = viz::ReadErrorTimeCsv(csv, &points);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(csv + ":3: seconds 'fast'"), std::string::npos)
      << s.message();
  { std::ofstream(csv) << "label,seconds,error\na,0.1,0\n"; }
  s = viz::ReadErrorTimeCsv(csv, &points);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(csv + ":2: error '0'"), std::string::npos)
      << s.message();
  viz::FrameSeries frames;
  { std::ofstream(csv) << "frame,bus_bytes\n0,1\n"; }
  s = viz::ReadFramesCsv(csv, &frames);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find(csv + ":1: no column 'float32_bus_bytes'"),
            std::string::npos)
      << s.message();
  {
    std::ofstream(csv)
        << "frame,bus_bytes,float32_bus_bytes,lane_occupancy,frame_cycles,"
           "float32_frame_cycles\n0,1,2,0.5,3,4\n1,1,2,0.5,3\n";
  }
  s = viz::ReadFramesCsv(csv, &frames);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(
      s.message().find(csv + ":3: column 'float32_frame_cycles': missing"),
      std::string::npos)
      << s.message();
  EXPECT_FALSE(viz::ReadFramesCsv(TempPath("none.csv"), &frames).ok());
}

TEST(NoDisplay, RunWritesTheVtpAndSaysWhyThereIsNoPicture) {
  if (std::getenv("DISPLAY") != nullptr) {
    GTEST_SKIP()
        << "DISPLAY is set; ctest's viz_no_display runs this with it unset";
  }
  RunOptions o = SmallRun();
  o.picture_frame = 1;
  o.charts = true;
  o.out_dir = TempPath("no_display_run");
  std::filesystem::remove_all(o.out_dir);
  RunResult r;
  const Status s = vpsim::Run(o, &r);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_TRUE(std::filesystem::exists(o.out_dir + "/frame_1.vtp"));
  EXPECT_TRUE(std::filesystem::exists(o.out_dir + "/frames.csv"));
  EXPECT_FALSE(std::filesystem::exists(o.out_dir + "/frame_1_bits.png"));
  EXPECT_FALSE(std::filesystem::exists(o.out_dir + "/bus_bytes.png"));
  EXPECT_NE(r.picture_message.find(
                "pictures need a display (DISPLAY is not set): run under "
                "xvfb-run -a"),
            std::string::npos)
      << r.picture_message;
  // The library calls say the same instead of letting VTK abort.
  const Mesh mesh = BundledBunny();
  const viz::MeshView view{mesh.positions.data(), mesh.vertex_count(),
                           mesh.indices.data(), mesh.indices.size()};
  const Status p = viz::RenderBitsPicture(view, r.vertex_data, r.vertex_camera,
                                          {}, TempPath("none.png"));
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.message().find("pictures need a display"), std::string::npos)
      << p.message();
  const Status c =
      viz::WriteChart({{"a", {0, 1}, {1, 2}}}, {}, TempPath("none_chart.png"));
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.message().find("pictures need a display"), std::string::npos)
      << c.message();
}

}  // namespace
}  // namespace vpsim
