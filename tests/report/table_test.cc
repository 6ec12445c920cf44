#include "idcal/report/table.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "idcal/core/run_directory.h"

namespace idcal {
namespace {
namespace fs = std::filesystem;

// Two methods, a min-best MAE column, a ± RMSE column and an integer column with an empty cell.
ResultTable SmallTable() {
  ResultTable table("accuracy", "Accuracy on the test set");
  table.AddTextColumn("Method");
  table.AddNumberColumn("MAE", "mm", BestMode::kMin);
  table.AddNumberColumn("RMSE", "mm", BestMode::kMin);
  table.AddNumberColumn("Runs");
  table.AddRow({TableCell::Text("GP"), TableCell::Number(0.4912, 2),
                TableCell::NumberStd(0.5721, 0.1738, 3), TableCell::Number(10, 0)});
  table.AddRow({TableCell::Text("SVR"), TableCell::Number(0.61, 2),
                TableCell::NumberStd(0.601, 0.2, 3), TableCell::Empty()});
  table.set_footnote("Best per column in bold.");
  return table;
}

TEST(TableCellTest, DisplayRoundsToDecimals) {
  EXPECT_EQ(TableCell::Number(0.4912, 2).Display(), "0.49");
  EXPECT_EQ(TableCell::Number(2.5, 0).Display(), "2");  // round half to even, like printf
  EXPECT_EQ(TableCell::Number(-0.001, 2).Display(), "0.00");
  EXPECT_EQ(TableCell::Number(-1.25, 1).Display(), "-1.2");
  EXPECT_EQ(TableCell::NumberStd(0.5721, 0.1738, 3).Display(), "0.572 \xC2\xB1 0.174");
  EXPECT_EQ(TableCell::Number(std::nan(""), 2).Display(), "nan");
  EXPECT_EQ(TableCell::Text("x").Display(), "x");
  EXPECT_EQ(TableCell::Empty().Display(), "");
  EXPECT_THROW(TableCell::Number(1.0, -1), std::invalid_argument);
  EXPECT_THROW(TableCell::Number(1.0, 18), std::invalid_argument);
}

TEST(ResultTableTest, MarkdownIsAlignedPipeTable) {
  const std::string expected =
      "**Accuracy on the test set**\n"
      "\n"
      "| Method | MAE [mm] |         RMSE [mm] | Runs |\n"
      "| :----- | -------: | ----------------: | ---: |\n"
      "| GP     | **0.49** | **0.572 \xC2\xB1 0.174** |   10 |\n"
      "| SVR    |     0.61 |     0.601 \xC2\xB1 0.200 |      |\n"
      "\n"
      "*Best per column in bold.*\n";
  EXPECT_EQ(SmallTable().ToMarkdown(), expected);
}

TEST(ResultTableTest, CsvHasFullPrecisionAndStdColumns) {
  const std::string expected =
      "Method,MAE [mm],RMSE [mm],RMSE_std [mm],Runs\n"
      "GP,0.49120000000000003,0.57210000000000005,0.17380000000000001,10\n"
      "SVR,0.60999999999999999,0.60099999999999998,0.20000000000000001,\n";
  EXPECT_EQ(SmallTable().ToCsv(), expected);
}

TEST(ResultTableTest, LatexIsBooktabsTabular) {
  const std::string expected =
      "% Accuracy on the test set\n"
      "\\begin{tabular}{lrrr}\n"
      "\\toprule\n"
      "Method & MAE [mm] & RMSE [mm] & Runs \\\\\n"
      "\\midrule\n"
      "GP & \\textbf{0.49} & \\textbf{0.572 $\\pm$ 0.174} & 10 \\\\\n"
      "SVR & 0.61 & 0.601 $\\pm$ 0.200 &  \\\\\n"
      "\\bottomrule\n"
      "\\multicolumn{4}{l}{\\footnotesize Best per column in bold.} \\\\\n"
      "\\end{tabular}\n";
  EXPECT_EQ(SmallTable().ToLatex(), expected);
}

TEST(ResultTableTest, LatexFloatHasCaptionAndLabel) {
  ResultTable table("ablation_grid", "Grid");
  table.AddNumberColumn("x");
  table.AddRow({TableCell::Number(-0.5, 1)});
  table.set_latex_float(true);
  const std::string expected =
      "\\begin{table}[htbp]\n"
      "\\centering\n"
      "\\caption{Grid}\n"
      "\\label{tab:ablation_grid}\n"
      "\\begin{tabular}{r}\n"
      "\\toprule\n"
      "x \\\\\n"
      "\\midrule\n"
      "$-$0.5 \\\\\n"
      "\\bottomrule\n"
      "\\end{tabular}\n"
      "\\end{table}\n";
  EXPECT_EQ(table.ToLatex(), expected);
}

TEST(ResultTableTest, BestMaxHighlightsAllTiesOfDisplayedValue) {
  ResultTable table("t", "");
  table.AddNumberColumn("R2", "", BestMode::kMax);
  table.AddRow({TableCell::Number(0.914, 2)});
  table.AddRow({TableCell::Number(0.906, 2)});  // also shows as 0.91
  table.AddRow({TableCell::Number(0.5, 2)});
  table.AddRow({TableCell::Number(std::nan(""), 2)});
  table.AddRow({TableCell::Text("n/a")});
  const auto best = table.BestCells();
  EXPECT_TRUE(best[0][0]);
  EXPECT_TRUE(best[1][0]);
  EXPECT_FALSE(best[2][0]);
  EXPECT_FALSE(best[3][0]);
  EXPECT_FALSE(best[4][0]);
  EXPECT_EQ(table.ToMarkdown(),
            "|       R2 |\n"
            "| -------: |\n"
            "| **0.91** |\n"
            "| **0.91** |\n"
            "|     0.50 |\n"
            "|      nan |\n"
            "|      n/a |\n");
}

TEST(ResultTableTest, NoHighlightWithoutBestMode) {
  ResultTable table("t", "");
  table.AddNumberColumn("a");
  table.AddRow({TableCell::Number(1, 0)});
  table.AddRow({TableCell::Number(2, 0)});
  EXPECT_EQ(table.ToMarkdown().find("**"), std::string::npos);
  EXPECT_EQ(table.ToLatex().find("textbf"), std::string::npos);
}

TEST(ResultTableTest, LatexEscapesSpecials) {
  EXPECT_EQ(EscapeLatex("a & b % c $ d # e _ f { g } h"),
            "a \\& b \\% c \\$ d \\# e \\_ f \\{ g \\} h");
  EXPECT_EQ(EscapeLatex("~^\\"), "\\textasciitilde{}\\textasciicircum{}\\textbackslash{}");
  EXPECT_EQ(EscapeLatex("\xC2\xB1 \xC2\xB5m 5\xC2\xB0 a<b"),
            "$\\pm$ $\\mu$m 5$^\\circ$ a\\textless{}b");
  EXPECT_EQ(EscapeLatex("two\nlines"), "two lines");

  ResultTable table("t", "50% of q_i");
  table.AddTextColumn("name_x");
  table.AddNumberColumn("err", "\xC2\xB5m");
  table.AddRow({TableCell::Text("A&B"), TableCell::Number(1, 0)});
  const std::string latex = table.ToLatex();
  EXPECT_NE(latex.find("% 50\\% of q\\_i\n"), std::string::npos) << latex;
  EXPECT_NE(latex.find("name\\_x & err [$\\mu$m] \\\\\n"), std::string::npos) << latex;
  EXPECT_NE(latex.find("A\\&B & 1 \\\\\n"), std::string::npos) << latex;
}

TEST(ResultTableTest, MarkdownEscapesPipesAndEmphasis) {
  EXPECT_EQ(EscapeMarkdown("a|b *c* d_e `f` \\"), "a\\|b \\*c\\* d\\_e \\`f\\` \\\\");
  ResultTable table("t", "");
  table.AddTextColumn("k|v");
  table.AddRow({TableCell::Text("x|y\nz")});
  EXPECT_EQ(table.ToMarkdown(),
            "| k\\|v   |\n"
            "| :----- |\n"
            "| x\\|y z |\n");
}

TEST(ResultTableTest, CsvQuotesPerRfc4180) {
  EXPECT_EQ(QuoteCsv("plain"), "plain");
  EXPECT_EQ(QuoteCsv("a,b"), "\"a,b\"");
  EXPECT_EQ(QuoteCsv("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(QuoteCsv("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(QuoteCsv(""), "");

  ResultTable table("t", "");
  table.AddTextColumn("name, full");
  table.AddNumberColumn("v");
  table.AddRow({TableCell::Text("GP \"RBF\""), TableCell::Number(0.1, 1)});
  EXPECT_EQ(table.ToCsv(),
            "\"name, full\",v\n"
            "\"GP \"\"RBF\"\"\",0.10000000000000001\n");
}

TEST(ResultTableTest, RejectsBadNamesAndRows) {
  EXPECT_THROW(ResultTable("", "c"), std::invalid_argument);
  EXPECT_THROW(ResultTable("a/b", "c"), std::invalid_argument);
  EXPECT_THROW(ResultTable(".hidden", "c"), std::invalid_argument);
  EXPECT_NO_THROW(ResultTable("ok_name-1.v2", "c"));

  ResultTable table("t", "");
  table.AddTextColumn("a");
  EXPECT_THROW(table.AddRow({}), std::invalid_argument);
  EXPECT_THROW(table.AddRow({TableCell::Empty(), TableCell::Empty()}), std::invalid_argument);
  table.AddRow({TableCell::Empty()});
  EXPECT_THROW(table.AddTextColumn("b"), std::logic_error);
  EXPECT_THROW(ResultTable("empty", "").ToMarkdown(), std::logic_error);
}

TEST(ResultTableTest, WriteTableWritesThreeFiles) {
  const fs::path root =
      fs::temp_directory_path() / ("idcal_table_test-" + std::to_string(::getpid()));
  fs::remove_all(root);
  const ResultTable table = SmallTable();
  {
    RunDirectory run = RunDirectory::Create(root.string(), false);
    WriteTable(table, &run);
    WriteTable(table, &run, "");
    run.Commit();
  }
  auto read = [](const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  EXPECT_EQ(read(root / "tables" / "accuracy.md"), table.ToMarkdown());
  EXPECT_EQ(read(root / "tables" / "accuracy.csv"), table.ToCsv());
  EXPECT_EQ(read(root / "tables" / "accuracy.tex"), table.ToLatex());
  EXPECT_EQ(read(root / "accuracy.csv"), table.ToCsv());
  EXPECT_THROW(WriteTable(table, nullptr), std::invalid_argument);
  fs::remove_all(root);
}

}  // namespace
}  // namespace idcal
