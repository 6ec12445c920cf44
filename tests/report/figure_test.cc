#include "idcal/report/figure.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "idcal/core/run_directory.h"

namespace idcal {
namespace {
namespace fs = std::filesystem;

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::size_t CountLines(const std::string& text) {
  std::size_t lines = 0;
  for (char c : text) lines += c == '\n';
  return lines;
}

Figure BarFigure() {
  Figure fig;
  fig.name = "mae_bars";
  fig.title = "MAE per method";
  fig.y_label = "MAE [mm]";
  fig.data = BarChart{{"GP", "SVR", "XGBoost", "kinematic only"},
                      {{"train", {0.41, 0.52, 0.47, 1.9}, {0.05, 0.07, 0.04, 0.2}},
                       {"test", {0.49, 0.61, 0.58, 2.1}, {0.06, 0.09, 0.05, 0.25}},
                       {"no error bars", {0.3, 0.4, 0.5, 1.0}, {}}}};
  return fig;
}

Figure ScatterFigure() {
  ScatterPanels scatter;
  const char* axes[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    ScatterPanel panel{std::string("axis ") + axes[a], {}, {}};
    for (int i = 0; i < 40; ++i) {
      const double measured = -2.0 + 0.1 * i + a;
      panel.measured.push_back(measured);
      panel.predicted.push_back(measured + 0.15 * std::sin(1.7 * i + a));
    }
    scatter.panels.push_back(std::move(panel));
  }
  Figure fig;
  fig.name = "pred_vs_meas";
  fig.title = "Predicted vs measured error";
  fig.x_label = "measured [mm]";
  fig.y_label = "predicted [mm]";
  fig.data = std::move(scatter);
  return fig;
}

Figure HeatFigure() {
  HeatMap heat;
  heat.x_labels = {"50", "100", "200", "400"};
  heat.y_labels = {"0.1", "0.3", "0.5"};
  heat.values = {{0.91, 0.72, 0.63, 0.58},
                 {0.85, 0.66, std::nan(""), 0.52},  // a missing cell
                 {0.80, 0.62, 0.55, 0.49}};
  heat.value_label = "MAE [mm]";
  Figure fig;
  fig.name = "ablation_grid";
  fig.title = "Ablation: membership value x sample count";
  fig.x_label = "sample count";
  fig.y_label = "membership value";
  fig.data = std::move(heat);
  return fig;
}

Figure LineFigure() {
  LinePlot lines;
  for (int s = 0; s < 3; ++s) {
    LineSeries series{"method " + std::to_string(s), {}, {}};
    for (int i = 1; i <= 8; ++i) {
      series.x.push_back(25.0 * i);
      series.y.push_back(2.0 / std::sqrt(i) + 0.2 * s);
    }
    lines.series.push_back(std::move(series));
  }
  Figure fig;
  fig.name = "learning_curve";
  fig.title = "Learning curve";
  fig.x_label = "training samples";
  fig.y_label = "MAE [mm]";
  fig.data = std::move(lines);
  return fig;
}

// Gives each test its own output directory and requires gnuplot (it is installed in CI).
class FigureTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(GnuplotAvailable()) << "gnuplot is required for the figure tests: install "
                                       "gnuplot-nox (apt-get install gnuplot-nox)";
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::temp_directory_path() /
            ("idcal_figure_test-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // Renders fig into a fresh run directory, commits it and checks the three files; returns the
  // figure directory.
  fs::path RenderAndCheck(const Figure& fig, std::size_t csv_data_rows) {
    FigureFiles files;
    {
      RunDirectory run = RunDirectory::Create(root_.string(), false);
      files = RenderFigure(fig, &run);
      run.Commit();
    }
    EXPECT_EQ(files.csv, "figures/" + fig.name + ".csv");
    EXPECT_EQ(files.script, "figures/" + fig.name + ".gp");
    EXPECT_EQ(files.png, "figures/" + fig.name + ".png");
    const std::string png = ReadAll(root_ / files.png);
    EXPECT_GT(png.size(), 1000u);
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    const std::string csv = ReadAll(root_ / files.csv);
    EXPECT_EQ(csv, FigureCsv(fig));
    EXPECT_EQ(CountLines(csv), csv_data_rows + 1) << csv;
    const std::string script = ReadAll(root_ / files.script);
    EXPECT_NE(script.find("'" + fig.name + ".csv'"), std::string::npos) << script;
    EXPECT_NE(script.find("set output '" + fig.name + ".png'"), std::string::npos) << script;
    return root_ / "figures";
  }

  fs::path root_;
};

TEST_F(FigureTest, BarChartRenders) {
  const Figure fig = BarFigure();
  RenderAndCheck(fig, 4);
  const std::string csv = FigureCsv(fig);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "category,train,train_err,test,test_err,no error bars");
  EXPECT_NE(csv.find("\nGP,0.40999999999999998,0.050000000000000003,"), std::string::npos) << csv;
  const std::string script = FigureScript(fig, true);
  EXPECT_NE(script.find("set style histogram errorbars"), std::string::npos);
  EXPECT_NE(script.find("using 6:(0) title 'no error bars'"), std::string::npos) << script;
}

TEST_F(FigureTest, ScatterPanelsRender) {
  const Figure fig = ScatterFigure();
  RenderAndCheck(fig, 120);
  const std::string script = FigureScript(fig, true);
  EXPECT_NE(script.find("set multiplot layout 1,3"), std::string::npos) << script;
  EXPECT_NE(script.find("title 'y = x'"), std::string::npos) << script;
  EXPECT_NE(script.find("set xlabel 'measured [mm]'"), std::string::npos) << script;
}

TEST_F(FigureTest, ScatterPanelsWrapIntoRows) {
  Figure fig = ScatterFigure();
  std::get<ScatterPanels>(fig.data).columns = 2;
  fig.x_label.clear();
  const std::string script = FigureScript(fig, true);
  EXPECT_NE(script.find("set multiplot layout 2,2"), std::string::npos) << script;
  EXPECT_NE(script.find("set xlabel 'measured'"), std::string::npos) << script;
  RenderAndCheck(fig, 120);
}

TEST_F(FigureTest, HeatMapRendersWithMissingCell) {
  const Figure fig = HeatFigure();
  RenderAndCheck(fig, 12);
  const std::string csv = FigureCsv(fig);
  EXPECT_NE(csv.find("\n2,1,nan,200,0.3\n"), std::string::npos) << csv;
  const std::string script = FigureScript(fig, true);
  EXPECT_NE(script.find("set xtics ('50' 0, '100' 1, '200' 2, '400' 3)"), std::string::npos);
  EXPECT_NE(script.find("with labels"), std::string::npos) << script;
}

TEST_F(FigureTest, LinePlotRenders) {
  Figure fig = LineFigure();
  std::get<LinePlot>(fig.data).log_x = true;
  RenderAndCheck(fig, 24);
  EXPECT_NE(FigureScript(fig, true).find("set logscale x"), std::string::npos);
}

TEST_F(FigureTest, ScriptRerunsByHandFromFigureDirectory) {
  const fs::path dir = RenderAndCheck(LineFigure(), 24);
  fs::remove(dir / "learning_curve.png");
  const std::string command = "cd '" + dir.string() + "' && gnuplot learning_curve.gp";
  ASSERT_EQ(std::system(command.c_str()), 0);
  EXPECT_EQ(ReadAll(dir / "learning_curve.png").substr(0, 4), "\x89PNG");
}

// Runs write scripts that pick the terminal themselves (no gnuplot call to list terminals):
// with cairo present they draw the picture the pngcairo script draws, byte for byte.
TEST_F(FigureTest, SelfChoosingScriptDrawsThePngcairoPicture) {
  for (const Figure& fig : {BarFigure(), ScatterFigure(), HeatFigure(), LineFigure()}) {
    const std::string script = FigureScript(fig);
    EXPECT_NE(script.find("GPVAL_TERMINALS"), std::string::npos);
    EXPECT_NE(script.find("set terminal png noenhanced"), std::string::npos);
    std::string png[2];
    for (int k = 0; k < 2; ++k) {
      const fs::path dir = root_ / (k == 0 ? "choose" : "cairo");
      fs::create_directories(dir);
      std::ofstream(dir / (fig.name + ".gp"), std::ios::binary) << (k == 0 ? script : FigureScript(fig, true));
      std::ofstream(dir / (fig.name + ".csv"), std::ios::binary) << FigureCsv(fig);
      const std::string command = "cd '" + dir.string() + "' && gnuplot " + fig.name + ".gp 2>/dev/null";
      ASSERT_EQ(std::system(command.c_str()), 0) << fig.name;
      png[k] = ReadAll(dir / (fig.name + ".png"));
    }
    EXPECT_EQ(png[0].substr(0, 4), "\x89PNG") << fig.name;
    EXPECT_EQ(png[0], png[1]) << fig.name;
  }
}

TEST_F(FigureTest, PlainPngTerminalScriptAlsoRenders) {
  // The fallback for a gnuplot without cairo: the same script with terminal png.
  fs::create_directories(root_);
  for (const Figure& fig : {BarFigure(), ScatterFigure(), HeatFigure(), LineFigure()}) {
    const std::string script = FigureScript(fig, false);
    EXPECT_NE(script.find("set terminal png noenhanced"), std::string::npos) << script;
    std::ofstream(root_ / (fig.name + ".gp"), std::ios::binary) << script;
    std::ofstream(root_ / (fig.name + ".csv"), std::ios::binary) << FigureCsv(fig);
    const std::string command =
        "cd '" + root_.string() + "' && gnuplot " + fig.name + ".gp 2>/dev/null";
    ASSERT_EQ(std::system(command.c_str()), 0) << fig.name;
    EXPECT_EQ(ReadAll(root_ / (fig.name + ".png")).substr(0, 4), "\x89PNG") << fig.name;
  }
}

TEST_F(FigureTest, TextIsEscapedForGnuplot) {
  EXPECT_EQ(GnuplotString("plain"), "'plain'");
  EXPECT_EQ(GnuplotString("it's"), "'it''s'");
  EXPECT_EQ(GnuplotString("two\nlines"), "'two'.\"\\n\".'lines'");
  EXPECT_EQ(GnuplotString("a\tb"), "'a b'");
  EXPECT_EQ(GnuplotString("`rm -rf x` \"q\" \\ @m"), "'`rm -rf x` \"q\" \\ @m'");

  // Hostile texts everywhere still render (no command substitution, no broken strings).
  Figure fig = BarFigure();
  fig.title = "It's \"quoted\", `echo no`,\nsecond line \\ @macro";
  fig.y_label = "a_b^c {d} 50%";
  auto& bars = std::get<BarChart>(fig.data);
  bars.categories[0] = "x, 'y'";
  bars.series[0].label = "sp\"ec'ial";
  RenderAndCheck(fig, 4);
  EXPECT_NE(FigureCsv(fig).find("\n\"x, 'y'\","), std::string::npos);
}

TEST_F(FigureTest, SeveralFiguresShareOneRunDirectory) {
  {
    RunDirectory run = RunDirectory::Create(root_.string(), false);
    RenderFigure(BarFigure(), &run, "plots");
    RenderFigure(HeatFigure(), &run, "");
    run.Commit();
  }
  EXPECT_TRUE(fs::is_regular_file(root_ / "plots" / "mae_bars.png"));
  EXPECT_TRUE(fs::is_regular_file(root_ / "ablation_grid.png"));
  EXPECT_TRUE(fs::is_regular_file(root_ / "ablation_grid.gp"));
}

// One gnuplot process for several figures: each script resets, so a log axis or a palette of one
// figure does not leak into the next; the pictures are the ones rendered alone.
TEST_F(FigureTest, SeveralFiguresRenderInOneGnuplotProcess) {
  {
    RunDirectory run = RunDirectory::Create(root_.string(), false);
    Figure log_lines = LineFigure();
    std::get<LinePlot>(log_lines.data).log_x = true;
    const std::vector<FigureFiles> files = RenderFigures({log_lines, BarFigure(), HeatFigure()}, &run);
    ASSERT_EQ(files.size(), 3u);
    EXPECT_EQ(files[1].png, "figures/mae_bars.png");
    run.Commit();
  }
  for (const char* png : {"mae_bars.png", "ablation_grid.png"}) {
    EXPECT_GT(fs::file_size(root_ / "figures" / png), 1000u) << png;
  }
  std::ifstream in(root_ / "figures" / "mae_bars.gp");
  const std::string bars((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(bars.find("reset\n"), bars.find('\n') + 1);  // right after the comment line
  EXPECT_NE(bars.find("unset output"), std::string::npos);
}

TEST(FigureValidationTest, InvalidFiguresAreRejected) {
  Figure bars = BarFigure();
  std::get<BarChart>(bars.data).series[1].values.pop_back();
  EXPECT_THROW(ValidateFigure(bars), std::invalid_argument);
  bars = BarFigure();
  std::get<BarChart>(bars.data).series[0].errors.push_back(1.0);
  EXPECT_THROW(ValidateFigure(bars), std::invalid_argument);
  bars = BarFigure();
  std::get<BarChart>(bars.data).series[0].errors[0] = -1.0;
  EXPECT_THROW(ValidateFigure(bars), std::invalid_argument);
  bars = BarFigure();
  std::get<BarChart>(bars.data).series[0].values[0] = INFINITY;
  EXPECT_THROW(ValidateFigure(bars), std::invalid_argument);

  Figure scatter = ScatterFigure();
  std::get<ScatterPanels>(scatter.data).panels[2].predicted.pop_back();
  EXPECT_THROW(ValidateFigure(scatter), std::invalid_argument);
  scatter.data = ScatterPanels{};
  EXPECT_THROW(ValidateFigure(scatter), std::invalid_argument);

  Figure heat = HeatFigure();
  std::get<HeatMap>(heat.data).values[1].push_back(1.0);
  EXPECT_THROW(ValidateFigure(heat), std::invalid_argument);
  heat = HeatFigure();
  std::get<HeatMap>(heat.data).y_labels.push_back("0.7");
  EXPECT_THROW(ValidateFigure(heat), std::invalid_argument);

  Figure lines = LineFigure();
  std::get<LinePlot>(lines.data).series[1].y.push_back(1.0);
  EXPECT_THROW(ValidateFigure(lines), std::invalid_argument);
  lines = LineFigure();
  std::get<LinePlot>(lines.data).series[0].y[0] = -1.0;
  std::get<LinePlot>(lines.data).log_y = true;
  EXPECT_THROW(ValidateFigure(lines), std::invalid_argument);

  Figure named = LineFigure();
  named.name = "../escape";
  EXPECT_THROW(ValidateFigure(named), std::invalid_argument);
  named.name = "";
  EXPECT_THROW(ValidateFigure(named), std::invalid_argument);
  EXPECT_NO_THROW(ValidateFigure(LineFigure()));
}

TEST(FigureValidationTest, RenderRejectsInvalidFigureBeforeWriting) {
  const fs::path root =
      fs::temp_directory_path() / ("idcal_figure_invalid-" + std::to_string(::getpid()));
  fs::remove_all(root);
  {
    RunDirectory run = RunDirectory::Create(root.string(), false);
    Figure fig = ScatterFigure();
    std::get<ScatterPanels>(fig.data).panels[0].measured.push_back(1.0);
    EXPECT_THROW(RenderFigure(fig, &run), std::invalid_argument);
    EXPECT_FALSE(fs::exists(run.Path("figures")));
  }
  EXPECT_FALSE(fs::exists(root));
}

// Puts directory dir alone on PATH for the lifetime of the object.
class ScopedPath {
 public:
  explicit ScopedPath(const fs::path& dir) {
    const char* old_path = std::getenv("PATH");
    saved_ = old_path != nullptr ? old_path : "";
    ::setenv("PATH", dir.c_str(), 1);
  }
  ~ScopedPath() { ::setenv("PATH", saved_.c_str(), 1); }

 private:
  std::string saved_;
};

TEST(FigureValidationTest, GnuplotFailureCarriesItsMessage) {
  const fs::path bin =
      fs::temp_directory_path() / ("idcal_figure_fake-" + std::to_string(::getpid()));
  fs::create_directories(bin);
  // A stand-in gnuplot that fails like a script error.
  std::ofstream(bin / "gnuplot")
      << "#!/bin/sh\necho 'line 3: undefined variable: boom' >&2\nexit 1\n";
  fs::permissions(bin / "gnuplot", fs::perms::owner_all);
  {
    const ScopedPath path(bin);
    RunDirectory run = RunDirectory::Create((bin / "run").string(), false);
    try {
      RenderFigure(LineFigure(), &run);
      ADD_FAILURE() << "RenderFigure succeeded although gnuplot failed";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("undefined variable: boom"), std::string::npos)
          << e.what();
    }
  }
  fs::remove_all(bin);
}

TEST(FigureValidationTest, MissingGnuplotIsAClearError) {
  const fs::path empty_dir =
      fs::temp_directory_path() / ("idcal_figure_nopath-" + std::to_string(::getpid()));
  fs::create_directories(empty_dir);
  {
    const ScopedPath path(empty_dir);
    EXPECT_FALSE(GnuplotAvailable());
    RunDirectory run = RunDirectory::Create((empty_dir / "run").string(), false);
    try {
      RenderFigure(LineFigure(), &run);
      ADD_FAILURE() << "RenderFigure succeeded without gnuplot on PATH";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "gnuplot not found: install gnuplot-nox");
    }
  }
  fs::remove_all(empty_dir);
  EXPECT_TRUE(GnuplotAvailable());
}

}  // namespace
}  // namespace idcal
