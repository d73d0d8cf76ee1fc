#pragma once
// The samples a run's metrics need (time, r, theta, alpha, V_m), kept with bounded memory: the first
// block in memory, and beyond it a spill file the metrics read back in one pass. The spill file is
// anonymous (O_TMPFILE in the temporary folder, else a name unlinked at once), so it never outlives the
// process, whatever ends it.

#include <cstddef>
#include <filesystem>
#include <vector>

#include "flm/paper/metrics.hpp"

namespace flm::study {

class sample_store final : public paper::sample_source {
public:
    /// `block` samples stay in memory (40 bytes each); more go to a spill file in `spill_folder` in
    /// blocks of that size. Throws std::invalid_argument for a block of 0.
    explicit sample_store(std::size_t block = default_block,
                          std::filesystem::path spill_folder = std::filesystem::temp_directory_path());
    ~sample_store() override;
    sample_store(const sample_store&) = delete;
    sample_store& operator=(const sample_store&) = delete;

    /// Appends one sample. Throws master::error(io_error) naming the folder when the spill file cannot be
    /// created or written (a full disk).
    void add(const paper::run_sample& s);

    [[nodiscard]] std::size_t size() const override { return spilled_ + memory_.size(); }
    [[nodiscard]] paper::run_sample at(std::size_t i) const override;
    void scan(const std::function<void(const paper::run_sample&)>& f) const override;

    /// Samples written to the spill file so far (0 while the run fits the block).
    [[nodiscard]] std::size_t spilled() const noexcept { return spilled_; }

    /// 16384 samples: 640 KiB, a 1.6 s run recorded every 0.1 ms (the paper's 2501-sample runs stay in
    /// memory).
    static constexpr std::size_t default_block = 16384;
    /// Samples read from the spill file at a time by scan().
    static constexpr std::size_t read_block = 4096;

private:
    void spill();
    std::size_t block_;
    std::filesystem::path folder_;
    std::vector<paper::run_sample> memory_; ///< samples spilled_ .. size()-1
    std::size_t spilled_ = 0;               ///< samples 0 .. spilled_-1 are in the file
    int fd_ = -1;
};

} // namespace flm::study
