// Memory block plus anonymous spill file.
#include "flm/study/sample_store.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <unistd.h>

#include "flm/master/errors.hpp"

namespace flm::study {

using master::errc;
using master::error;

static_assert(std::is_trivially_copyable_v<paper::run_sample>);

namespace {

constexpr std::size_t sample_bytes = sizeof(paper::run_sample);

[[noreturn]] void io_failure(const std::filesystem::path& folder, const char* what) {
    throw error(errc::io_error, folder.string() + ": cannot " + what + " the run's spill file of samples (" +
                                    std::strerror(errno) + ")");
}

// pread until `bytes` bytes are in.
void read_exact(int fd, void* into, std::size_t bytes, std::size_t offset,
                const std::filesystem::path& folder) {
    auto* p = static_cast<char*>(into);
    std::size_t got = 0;
    while (got < bytes) {
        const ssize_t n = ::pread(fd, p + got, bytes - got, static_cast<off_t>(offset + got));
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            io_failure(folder, "read");
        got += static_cast<std::size_t>(n);
    }
}

} // namespace

sample_store::sample_store(std::size_t block, std::filesystem::path spill_folder)
    : block_(block), folder_(std::move(spill_folder)) {
    if (block_ == 0)
        throw std::invalid_argument("sample_store: the block must hold at least one sample");
}

sample_store::~sample_store() {
    if (fd_ >= 0)
        ::close(fd_);
}

void sample_store::add(const paper::run_sample& s) {
    if (memory_.size() == block_)
        spill();
    if (memory_.capacity() == 0)
        memory_.reserve(std::min<std::size_t>(block_, 4096));
    memory_.push_back(s);
}

void sample_store::spill() {
    if (fd_ < 0) {
#ifdef O_TMPFILE
        fd_ = ::open(folder_.c_str(), O_TMPFILE | O_RDWR | O_EXCL | O_CLOEXEC, 0600);
#endif
        if (fd_ < 0) { // a file system without O_TMPFILE: a unique name, unlinked at once
            std::string name = (folder_ / "flm-cosim-samples-XXXXXX").string();
            fd_ = ::mkostemp(name.data(), O_CLOEXEC);
            if (fd_ < 0)
                io_failure(folder_, "create");
            ::unlink(name.c_str());
        }
    }
    const auto* bytes = reinterpret_cast<const char*>(memory_.data());
    std::size_t left = memory_.size() * sample_bytes;
    auto offset = static_cast<off_t>(spilled_ * sample_bytes);
    while (left > 0) {
        const ssize_t n = ::pwrite(fd_, bytes, left, offset);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            io_failure(folder_, "write");
        bytes += n;
        left -= static_cast<std::size_t>(n);
        offset += n;
    }
    spilled_ += memory_.size();
    memory_.clear();
}

paper::run_sample sample_store::at(std::size_t i) const {
    if (i >= size())
        throw std::out_of_range("sample_store: no sample " + std::to_string(i));
    if (i >= spilled_)
        return memory_[i - spilled_];
    paper::run_sample s;
    read_exact(fd_, &s, sample_bytes, i * sample_bytes, folder_);
    return s;
}

void sample_store::scan(const std::function<void(const paper::run_sample&)>& f) const {
    if (spilled_ > 0) {
        std::vector<paper::run_sample> buffer(std::min(read_block, spilled_));
        for (std::size_t first = 0; first < spilled_; first += buffer.size()) {
            const std::size_t count = std::min(buffer.size(), spilled_ - first);
            read_exact(fd_, buffer.data(), count * sample_bytes, first * sample_bytes, folder_);
            for (std::size_t i = 0; i < count; ++i)
                f(buffer[i]);
        }
    }
    for (const auto& s : memory_)
        f(s);
}

} // namespace flm::study
