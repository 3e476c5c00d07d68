// strategy.cpp — a run's population by strategy (see strategy.hpp).
#include "mien/evolver/strategy.hpp"

#include "mien/evolver/mien_population.hpp"
#include "mien/evolver/population.hpp"

namespace mien::evolver {

std::unique_ptr<RunPopulation> make_strategy(const GaParams& params, const std::vector<std::string>& controls,
                                        const std::vector<StartFace>& start) {
  if (params.strategy == Strategy::Mien) return std::make_unique<MienPopulation>(params, controls, start);
  return std::make_unique<Population>(params, controls);
}

std::unique_ptr<RunPopulation> restore_strategy(const GaParams& params, const std::vector<std::string>& controls,
                                           const std::vector<StartFace>& start, int generation,
                                           std::vector<Chromosome> members, std::vector<Chromosome> archive,
                                           std::uint64_t next_id) {
  if (params.strategy == Strategy::Mien)
    return std::make_unique<MienPopulation>(params, controls, start, generation, std::move(members),
                                            std::move(archive), next_id);
  return std::make_unique<Population>(params, controls, generation, std::move(members), next_id);
}

}  // namespace mien::evolver
