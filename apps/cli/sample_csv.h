// sample_csv: the `eval --at SAMPLES.csv` reader. The file has the header `face,u,v` and one
// sample per row; a bad row (not three numbers, face out of range, a hole face, (u, v)
// outside the face's domain) throws CliError "PATH:ROW: what is wrong". Also fuzzed
// (fuzz/fuzz_samples.cpp), hence the stream overload.
#pragma once

#include "subdiv/eval/limit_eval.h"

#include <istream>
#include <string>
#include <vector>

namespace subdiv::cli {

struct Sample {
  int face;
  double u, v;
};

std::vector<Sample> read_samples(std::istream& in, const std::string& path, const LimitEvaluator& eval);
std::vector<Sample> read_samples(const std::string& path, const LimitEvaluator& eval);

}  // namespace subdiv::cli
