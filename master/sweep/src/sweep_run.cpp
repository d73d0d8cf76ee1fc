// A sweep streamed into its folder (sweep_run.hpp).
#include "flm/sweep/sweep_run.hpp"

#include <algorithm>
#include <cstdio>
#include <ostream>

#include "flm/master/errors.hpp"
#include "flm/master/interruption.hpp"
#include "flm/master/safe_output.hpp"
#include "flm/study/batch.hpp"
#include "flm/study/files.hpp"
#include "flm/sweep/sweep_reader.hpp"
#include "flm/sweep/sweep_table.hpp"

namespace flm::sweep {

using namespace flm::master;
namespace fs = std::filesystem;
using study::run_status;

namespace {

constexpr const char* csv_name = "sweep.csv";
constexpr const char* partial_name = "sweep.partial.csv";
constexpr const char* manifest_name = "sweep.manifest";
constexpr const char* series_name = "series";

// Entries of ours in a sweep folder: results, manifest, series, and the temporaries of safe_output.hpp
// (`<name>.tmp-<random>`) an immediate exit could not remove (SIGKILL).
bool ours(const std::string& name) {
    for (const char* n : {csv_name, partial_name, manifest_name, series_name})
        if (name == n || name.rfind(std::string(n) + ".tmp-", 0) == 0)
            return true;
    return false;
}

std::string listing(const fs::path& dir) {
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
        names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    std::string s;
    for (std::size_t i = 0; i < names.size() && i < 4; ++i)
        s += (i ? ", " : "") + names[i];
    return s + (names.size() > 4 ? ", ..." : "");
}

// The rows of the sweep.partial.csv being resumed, in file order, each checked; ascending run_index.
class old_rows {
public:
    old_rows(const fs::path& file, const row_rules& rules)
        : reader_(file, file.parent_path().string(), rules, true) {
        advance();
    }
    /// The current row, if any.
    const checked_row* current() const { return row_ ? &*row_ : nullptr; }
    void advance() {
        row_ = reader_.next();
        if (row_) {
            if (previous_ && row_->run_index <= *previous_)
                throw error(errc::bad_input_file,
                            reader_.where() + ": run " + std::to_string(row_->run_index) + " after run " +
                                std::to_string(*previous_) + ": the rows are out of order");
            previous_ = row_->run_index;
        }
    }
    /// Moves past the rows before run `index`; true when run `index` has a complete (ok or diverged) row.
    bool complete(std::size_t index) {
        while (row_ && row_->run_index < index)
            advance();
        return row_ && row_->run_index == index && row_->status != run_status::failed;
    }

private:
    sweep_reader reader_;
    std::optional<checked_row> row_;
    std::optional<std::size_t> previous_;
};

struct folder_state {
    bool partial = false;          ///< a sweep.partial.csv to resume
    bool already_complete = false; ///< --resume: sweep.csv is there
};

folder_state prepare_folder(const sweep_plan& plan, const sweep_run_options& o) {
    folder_state st;
    std::error_code ec;
    if (o.mode == folder_mode::overwrite && fs::is_directory(o.out, ec)) {
        for (const auto& e : fs::directory_iterator(o.out, ec))
            if (ours(e.path().filename().string())) {
                fs::remove_all(e.path(), ec);
                if (ec)
                    throw error(errc::io_error, e.path().string() + ": cannot remove (" + ec.message() + ")");
            }
    }
    if (o.mode == folder_mode::resume) {
        const fs::path file = o.out / manifest_name;
        const manifest theirs = parse_manifest(study::read_file(file), file.string());
        if (const auto diff = definition_difference(plan.definition_manifest, theirs))
            throw error(errc::usage, "--resume: " + o.out.string() + " holds another sweep: its " +
                                         manifest_name + " has " + *diff);
        for (const char* key : {"shard", "save_series"})
            if (theirs.get(key) != plan.definition_manifest.get(key))
                throw error(errc::usage, "--resume: " + o.out.string() + " was swept with " + key + "=" +
                                             theirs.get(key).value_or("") + ", not " +
                                             plan.definition_manifest.get(key).value_or(""));
        st.already_complete = fs::is_regular_file(o.out / csv_name, ec);
        st.partial = fs::is_regular_file(o.out / partial_name, ec);
    } else {
        fs::create_directories(o.out, ec);
        if (ec)
            throw error(errc::io_error,
                        o.out.string() + ": cannot create the output folder (" + ec.message() + ")");
        master::write_output(o.out / manifest_name, format_manifest(plan.definition_manifest));
    }
    if (plan.save_series) {
        fs::create_directories(o.out / series_name, ec);
        if (ec)
            throw error(errc::io_error,
                        (o.out / series_name).string() + ": cannot create (" + ec.message() + ")");
    }
    return st;
}

study::scenario scenario_of(const sweep_plan& plan, const sweep_run_options& o, std::size_t run_index,
                            const std::vector<double>& values) {
    study::scenario s;
    s.id = {"run_" + std::to_string(run_index), "sweep", 1.0};
    const auto& sys = plan.system.structure;
    for (std::size_t j = 0; j < plan.targets.size(); ++j)
        s.overrides.emplace_back(plan.targets[j], typed_value(sys, plan.targets[j], values[j]));
    s.experiment = plan.experiment;
    s.slave = plan.slave;
    static const char* const headers[] = {"r", "theta", "alpha", "V_m"};
    for (std::size_t k = 0; k < 4; ++k)
        s.columns.push_back({plan.signals[k], headers[k]});
    s.disturbance = plan.disturbance;
    s.divergence_bound = plan.divergence_bound;
    if (plan.save_series) {
        s.series_file = o.out / series_name / ("run_" + std::to_string(run_index) + ".csv");
        std::error_code ec;
        fs::remove(fs::path(s.series_file->string() + ".partial.csv"), ec); // of an interrupted earlier try
    }
    return s;
}

struct run_result {
    std::vector<double> values;
    study::scenario_result result;
};

} // namespace

void check_output_folder(const fs::path& out, folder_mode mode) {
    std::error_code ec;
    if (!fs::exists(out, ec)) {
        if (mode == folder_mode::resume)
            throw error(errc::usage,
                        "--resume: " + out.string() + " does not exist: there is no sweep to resume");
        return;
    }
    if (!fs::is_directory(out, ec))
        throw error(errc::usage, "--out " + out.string() + ": not a folder");
    if (mode == folder_mode::fresh && !fs::is_empty(out, ec))
        throw error(errc::usage,
                    "--out " + out.string() + " is not empty (" + listing(out) +
                        "): give --resume to continue the sweep in it, or --overwrite to replace it");
    if (mode == folder_mode::resume && !fs::is_regular_file(out / manifest_name, ec))
        throw error(errc::usage,
                    "--resume: " + out.string() + " has no " + manifest_name + ": not a sweep folder");
}

sweep_outcome run_sweep(const sweep_plan& plan, const sweep_run_options& o) {
    const auto began = std::chrono::steady_clock::now();
    check_output_folder(o.out, o.mode);
    const folder_state st = prepare_folder(plan, o);
    sweep_outcome out;
    out.runs = shard_run_count(plan.runs, plan.holder);
    if (st.already_complete) {
        out.already_complete = out.complete = true;
        return out;
    }
    const sweep_layout layout{plan.definition.columns()};
    const row_rules rules{&layout, &plan.definition, plan.runs, plan.holder, true};
    const fs::path partial = o.out / partial_name;

    // What an interrupted sweep left: its complete rows are kept; the nominal run's RMSE from its row.
    std::optional<double> rmse_nominal;
    bool nominal_done = false;
    std::size_t to_run = out.runs;
    if (st.partial) {
        old_rows scan(partial, rules);
        for (; scan.current(); scan.advance()) {
            const auto& row = *scan.current();
            if (row.status == run_status::failed)
                continue;
            --to_run;
            if (plan.nominal && row.run_index == *plan.nominal) {
                nominal_done = true;
                rmse_nominal = row.rmse;
            }
        }
    }
    std::optional<old_rows> dispatch_cursor;
    std::optional<old_rows> copy_cursor;
    if (st.partial) {
        dispatch_cursor.emplace(partial, rules);
        copy_cursor.emplace(partial, rules);
    }
    study::line_file file =
        st.partial ? study::line_file::replace(partial) : study::line_file::create(partial, {});
    file.write_line(layout.header());

    const auto copy_until = [&](std::size_t index) { // the kept rows before run `index`
        if (!copy_cursor)
            return;
        while (const auto* row = copy_cursor->current()) {
            if (row->run_index >= index) {
                if (row->run_index == index)
                    copy_cursor->advance(); // run again now
                return;
            }
            if (row->status != run_status::failed) {
                file.write_line(row_text_with_ri(*row, layout, rmse_nominal));
                ++out.kept;
            }
            copy_cursor->advance();
        }
    };

    std::size_t position = 0;
    const auto next = [&]() -> std::optional<std::uint64_t> {
        while (position < out.runs) {
            const std::size_t index = shard_run_index(plan.holder, position++);
            if (!dispatch_cursor || !dispatch_cursor->complete(index))
                return index;
        }
        return std::nullopt;
    };
    const auto work = [&](std::uint64_t index) {
        run_result r;
        r.values = plan.definition.column_values(index);
        r.result = study::run_scenario(plan.system, scenario_of(plan, o, index, r.values));
        return r;
    };
    std::size_t finished = 0;
    const auto on_finished = [&](std::uint64_t index, const run_result& r) {
        const auto& res = r.result;
        if (plan.nominal && index == *plan.nominal)
            rmse_nominal = res.metrics ? std::optional<double>(res.metrics->RMSE_rad) : std::nullopt;
        if (o.progress == nullptr || res.status == run_status::interrupted)
            return;
        char line[160];
        std::snprintf(line, sizeof line, "flm-cosim sweep: [%zu/%zu] run %llu ", ++finished, to_run,
                      static_cast<unsigned long long>(index));
        *o.progress << line;
        if (res.status == run_status::ok) {
            std::snprintf(line, sizeof line, "done (%.2f s)\n", res.seconds);
            *o.progress << line;
        } else {
            *o.progress << (res.status == run_status::diverged ? "diverged: " : "FAILED: ") << res.message
                        << "\n";
        }
    };
    const auto deliver = [&](std::uint64_t index, run_result&& r) {
        copy_until(index);
        auto& res = r.result;
        if (res.status == run_status::interrupted)
            return;
        sweep_row row{index, std::move(r.values), res.status, std::move(res.metrics)};
        if (row.metrics)
            row.metrics->RI = ri_against(rmse_nominal, row.metrics->RMSE_rad);
        file.write_line(format_sweep_row(row));
        switch (res.status) {
        case run_status::ok:
            ++out.ok;
            break;
        case run_status::diverged:
            ++out.diverged;
            break;
        default: {
            ++out.failed;
            std::string why = res.message;
            std::replace(why.begin(), why.end(), '\n', ' ');
            std::replace(why.begin(), why.end(), '\r', ' ');
            file.write_line("# FAILED: run " + std::to_string(index) + ": " + why);
        }
        }
    };
    study::batch_options bo;
    bo.jobs = std::max<std::size_t>(1, std::min(o.jobs, std::max<std::size_t>(to_run, 1)));
    bo.window = o.window > 0 ? o.window : std::max<std::size_t>(64, 16 * bo.jobs);
    if (plan.nominal && plan.holder.holds(*plan.nominal) && !nominal_done)
        bo.first = *plan.nominal;
    bo.stop = [] {
        return interruption::requested() != 0;
    };
    if (o.progress != nullptr)
        *o.progress << "flm-cosim sweep: " << to_run << " of " << plan.runs << " runs (shard "
                    << plan.holder.str() << (st.partial ? ", resumed" : "") << "), " << bo.jobs
                    << " in parallel, results in " << o.out.string() << "\n";
    try {
        study::run_batch<run_result>(bo, next, work, on_finished, deliver);
        copy_until(plan.runs); // every kept row after the last run of this invocation
    } catch (const std::exception& e) {
        try { // the rows so far stay, marked (a full disk may refuse even this: the rows are there anyway)
            std::string line = master::incomplete_line(std::string("stopped by an error: ") + e.what());
            line.pop_back(); // write_line adds the newline
            file.write_line(line);
            file.commit();
        } catch (const std::exception&) {
        }
        throw;
    }

    out.not_run = out.runs - (out.kept + out.ok + out.diverged + out.failed);
    out.complete = out.not_run == 0 && out.failed == 0;
    if (!out.complete) {
        std::string line = "# INCOMPLETE: ";
        if (out.not_run > 0) {
            out.signal = interruption::requested();
            line += (out.signal != 0 ? "interrupted by " + interruption::signal_name(out.signal)
                                     : std::string("interrupted")) +
                    ": " + std::to_string(out.kept + out.ok + out.diverged) + " of " +
                    std::to_string(out.runs) + " runs done; continue with --resume";
            if (out.failed > 0)
                line += "; " + std::to_string(out.failed) + " failed";
        } else {
            line += std::to_string(out.failed) + " of " + std::to_string(out.runs) + " runs failed";
        }
        file.write_line(line);
    }
    file.commit();
    if (out.complete) {
        std::error_code ec;
        fs::rename(partial, o.out / csv_name, ec);
        if (ec)
            throw error(errc::io_error,
                        (o.out / csv_name).string() + ": cannot write (" + ec.message() + ")");
    }
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    return out;
}

} // namespace flm::sweep
