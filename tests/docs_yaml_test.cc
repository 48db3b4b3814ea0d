// Every ```yaml block in README.md and docs/*.md is read by the reader it
// documents, exactly as written (issue 15, item 19: the docs/datasets.md
// block failed with "'potential' needs 'preset: seed'"). Blocks with a
// `preset:` or `policy:` key are generate specs (ReadGenerateSpecFile), the
// others problem files (ParseProblem).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/test_util.h"
#include <nullspace/datasets/io/generate_spec_file.h>
#include <nullspace/problems/problem_file.h>

namespace nullspace {
namespace {

struct Block {
  std::string file;
  int line = 0;
  std::string text;
};

std::vector<Block> YamlBlocks(const std::string& name) {
  std::ifstream in(std::string(NULLSPACE_SOURCE_DIR) + "/" + name);
  EXPECT_TRUE(in.good()) << name;
  std::vector<Block> blocks;
  std::string line;
  int number = 0;
  Block* open = nullptr;
  while (std::getline(in, line)) {
    ++number;
    if (open == nullptr && line.rfind("```yaml", 0) == 0) {
      blocks.push_back({name, number + 1, ""});
      open = &blocks.back();
    } else if (open != nullptr && line.rfind("```", 0) == 0) {
      open = nullptr;
    } else if (open != nullptr) {
      open->text += line + "\n";
    }
  }
  return blocks;
}

bool HasTopLevelKey(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key + ":", 0) == 0) return true;
  }
  return false;
}

TEST(DocsYaml, EveryBlockIsReadAsWritten) {
  int checked = 0;
  for (const char* name :
       {"README.md", "docs/interface.md", "docs/datasets.md", "docs/methods.md",
        "docs/potential.md", "docs/policy.md", "docs/behaviour.md",
        "docs/metrics.md", "docs/performance.md"}) {
    for (const Block& block : YamlBlocks(name)) {
      SCOPED_TRACE(block.file + ":" + std::to_string(block.line));
      if (HasTopLevelKey(block.text, "preset") ||
          HasTopLevelKey(block.text, "policy")) {
        const std::string path =
            test::WriteTempFile("docs_spec.yaml", block.text);
        std::string output;
        EXPECT_NO_THROW(ReadGenerateSpecFile(path, &output)) << block.text;
      } else {
        EXPECT_NO_THROW(ParseProblem(block.text, block.file)) << block.text;
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 3);  // README, interface.md, datasets.md at least
}

}  // namespace
}  // namespace nullspace
