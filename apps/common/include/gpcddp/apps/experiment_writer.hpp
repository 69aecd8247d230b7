#pragma once
// The HDF5 file of an experiment (layout in the README), written as the experiment runs: the
// scenario when the writer is made, each method's realizations streamed chunk by chunk into
// chunked, compressed datasets (RealizationSink), and the summaries, plans and cycles at the
// end. The file lives under a temporary name until finish() renames it; a writer destroyed
// before finish() (error, SIGINT) removes it, so no partial file ever has the final name.
#include <map>
#include <memory>
#include <string>

#include "gpcddp/apps/experiment.hpp"

namespace gpcddp::io {
class H5Writer;
}

namespace gpcddp::apps {

class ExperimentWriter final : public RealizationSink {
 public:
  ExperimentWriter(const std::string& path, const Scenario& scenario, int realizations,
                   std::uint64_t seed);
  ~ExperimentWriter() override;

  void beginMethod(const std::string& method) override;
  void append(const std::string& method, int first,
              const std::vector<montecarlo::Realization>& chunk,
              const Eigen::MatrixXd& collisions) override;

  /// Writes /basis and every method's summary, plan and cycles, then commits the file
  /// (replacing an existing one only with replaceExisting; see io::H5Writer::commit).
  void finish(const ExperimentResult& result, bool replaceExisting);

 private:
  std::unique_ptr<io::H5Writer> writer_;
  const apps::ExperimentSpec& spec_;
  int realizations_;
  std::map<std::string, std::int64_t> parameterRedraws_;  // per method
};

}  // namespace gpcddp::apps
