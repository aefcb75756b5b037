// docs/OPTIONS.md is generated from the parsers (`subdiv help-options --markdown`); this test
// fails when the two differ, so that the table cannot go stale. Regenerate with
//   build/bin/subdiv help-options --markdown > docs/OPTIONS.md
#include "cli_run.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <sstream>

using namespace subdiv;

TEST(CliOptionsDoc, OptionsMdIsWhatTheParsersSay) {
  if (!SUBDIV_TEST_HAVE_RENDER)
    GTEST_SKIP() << "built without the renderer: render and sheet have no options here, docs/OPTIONS.md has them";
  const test::CliRun r = test::run_subdiv("help-options --markdown", test::Stderr::Capture);
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(test::source_dir() + "/docs/OPTIONS.md");
  ASSERT_TRUE(in) << "docs/OPTIONS.md is missing";
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (doc == r.out) return;
  // The first line that differs, to say where.
  std::istringstream a(doc), b(r.out);
  std::string la, lb;
  int line = 1;
  while (std::getline(a, la) && std::getline(b, lb) && la == lb) ++line;
  ADD_FAILURE() << "docs/OPTIONS.md differs from `subdiv help-options --markdown` at line " << line
                << ":\n  doc:    " << la << "\n  parser: " << lb
                << "\nregenerate: build/bin/subdiv help-options --markdown > docs/OPTIONS.md";
}

// Every command is in the table, with -h/--help, and the aliases of the one vocabulary.
TEST(CliOptionsDoc, TheTableNamesEveryCommandAndTheVocabulary) {
  const test::CliRun r = test::run_subdiv("help-options --markdown");
  ASSERT_EQ(r.status, 0);
  for (const char* cmd :
       {"convert", "curvature", "eval", "info", "integrate", "optimize", "prt", "refine", "smooth", "tessellate"})
    EXPECT_NE(r.out.find(std::string("## `subdiv ") + cmd + "`"), std::string::npos) << cmd;
  for (const char* name : {"`--tolerance, --tol`", "`-l, --level`", "`--prt-samples, --directions`", "`--gtol`"})
    EXPECT_NE(r.out.find(name), std::string::npos) << name;
  EXPECT_NE(r.out.find("old spelling of --prt-samples"), std::string::npos);
}
