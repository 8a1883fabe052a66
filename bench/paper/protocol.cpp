// The protocol's configurations (protocol.hpp).

#include "protocol.hpp"

#include <sstream>

namespace pipegrasp::cli::bench {
namespace {

// Table 5: ne, nre, nb, nrb, ns and the iterations of the nine BA sets.
struct BeesSet {
  int ne, nre, nb, nrb, ns, iterations, global_search_percent;
};
constexpr BeesSet kTable5[9] = {
    {1, 12, 7, 3, 34, 45, 10}, {1, 15, 7, 5, 51, 30, 10}, {1, 20, 15, 5, 102, 15, 10},
    {1, 12, 5, 3, 34, 45, 30}, {1, 15, 6, 4, 51, 30, 30}, {1, 20, 11, 5, 102, 15, 30},
    {1, 10, 4, 3, 34, 45, 45}, {1, 12, 5, 4, 51, 30, 45}, {1, 15, 9, 5, 102, 15, 45},
};
constexpr int kPopulations[3] = {34, 51, 102};
constexpr double kMutationRates[3] = {0.2, 0.3, 0.4};
constexpr double kConnectivities[3] = {0.1, 0.5, 1.0};
const char* const kStrategies[4] = {"str1", "str2", "str3", "str4"};


parse::OptimiserSettings bees_settings(const BeesSet& set, const std::string& strategy) {
  parse::OptimiserSettings s;
  s.algorithm = "bees";
  s.strategy = strategy;
  s.max_iterations = set.iterations;
  // stlim, the initial neighbourhood and the shrink factor keep the schema's defaults.
  s.bees.ns = set.ns;
  s.bees.ne = set.ne;
  s.bees.nb = set.nb;
  s.bees.nre = set.nre;
  s.bees.nrb = set.nrb;
  return s;
}

}  // namespace

std::string format_number(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

std::string Configuration::column() const {
  if (algorithm == "bees") return "Str" + strategy.substr(3) + "(BA)";
  if (algorithm == "ga") return "GA";
  if (algorithm == "pso") return "PSO";
  return algorithm;
}

std::vector<Configuration> paper_configurations() {
  std::vector<Configuration> all;
  for (const char* strategy : kStrategies) {
    for (int i = 0; i < 9; ++i) {
      const BeesSet& b = kTable5[i];
      Configuration c;
      c.algorithm = "bees";
      c.strategy = strategy;
      c.set = i + 1;
      c.population = b.ns;
      c.global_search_percent = b.global_search_percent;
      c.settings = bees_settings(b, strategy);
      const int scouts = b.ns - b.ne * b.nre - (b.nb - b.ne) * b.nrb;
      c.params = "ne=" + std::to_string(b.ne) + " nre=" + std::to_string(b.nre) + " nb=" + std::to_string(b.nb) +
                 " nrb=" + std::to_string(b.nrb) + " scouts=" + std::to_string(scouts) + " ns=" + std::to_string(b.ns) +
                 " iterations=" + std::to_string(b.iterations);
      all.push_back(c);
    }
  }
  for (const char* algorithm : {"ga", "pso"}) {
    for (int p = 0; p < 3; ++p) {
      for (int k = 0; k < 3; ++k) {
        Configuration c;
        c.algorithm = algorithm;
        c.set = 3 * p + k + 1;
        c.population = kPopulations[p];
        c.settings.algorithm = algorithm;
        c.settings.max_iterations = kGraspBudget / kPopulations[p];
        const std::string iterations = " iterations=" + std::to_string(c.settings.max_iterations);
        if (c.algorithm == "ga") {
          c.settings.ga = {kPopulations[p], kMutationRates[k]};
          c.params = "population=" + std::to_string(kPopulations[p]) +
                     " mutation_rate=" + format_number(kMutationRates[k]) + iterations;
        } else {
          c.settings.pso = {kPopulations[p], kConnectivities[k]};
          c.params = "population=" + std::to_string(kPopulations[p]) +
                     " connectivity=" + format_number(kConnectivities[k]) + iterations;
        }
        all.push_back(c);
      }
    }
  }
  for (auto peer : {optimise::PeerAlgorithm::pso, optimise::PeerAlgorithm::sga, optimise::PeerAlgorithm::bee_colony,
                    optimise::PeerAlgorithm::de}) {
    for (int p = 0; p < 3; ++p) {
      Configuration c;
      c.algorithm = optimise::peer_name(peer);
      c.set = p + 1;
      c.population = kPopulations[p];
      optimise::PeerSettings settings;
      settings.algorithm = peer;
      settings.population = kPopulations[p];
      settings.budget = kGraspBudget;
      c.peer = settings;
      c.params = "population=" + std::to_string(kPopulations[p]) +
                 " generations=" + std::to_string(optimise::peer_generations(settings)) +
                 " budget=" + std::to_string(kGraspBudget);
      all.push_back(c);
    }
  }
  return all;
}

parse::OptimiserSettings single_ik_settings() {
  parse::OptimiserSettings s = bees_settings(kTable5[6], "str3");
  s.max_iterations = 30;
  return s;
}

}  // namespace pipegrasp::cli::bench
