// SPDX-License-Identifier: MIT
#pragma once
// The operator registry: every tone mapping operator, its parameters (name, help, unit,
// default, range) and its output kind are declared once, here read by the command-line
// parser, the help, `hdrtone list`, the per-operator executables and the tests.

#include <any>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hdrtone/display.hpp"
#include "hdrtone/image.hpp"

namespace hdrtone {

// Whether an operator's result still needs a display transfer function (display_linear) or is
// already the value to put in the file (display_encoded).
enum class OutputKind { display_linear, display_encoded };

// What an operator looks at to map a pixel: the pixel alone (pointwise: per value or per
// pixel, no statistics), statistics of the whole image gathered in one pass before a
// pointwise map (global), or neighbourhoods (local: blurs, pyramids, solvers). Streaming and
// the tests key off it.
enum class Scope { pointwise, global, local };

class ParamValues;

// text: a value with its own syntax (e.g. --encode gamma:2.2), checked by ParamSpec::check_text.
enum class ParamType { real, integer, flag, choice, text };

struct ParamSpec {
    std::string_view name;  // command-line name, without the leading "--"
    ParamType type = ParamType::real;
    std::string_view help;
    std::string_view unit;           // e.g. "EV", "pixels"; empty when unitless
    double default_value = 0;        // real, integer; flags default to off
    std::string_view auto_default;   // when not empty the default is computed from the image,
                                     // and this says how ("the largest luminance")
    double min = -std::numeric_limits<double>::infinity();
    double max = std::numeric_limits<double>::infinity();
    bool min_exclusive = false;
    bool max_exclusive = false;
    bool allow_infinity = false;  // also accept "inf" (e.g. an infinite white point)
    std::span<const std::string_view> choices;  // for ParamType::choice
    std::string_view default_choice;            // for ParamType::choice and ParamType::text
    // For ParamType::text: the accepted syntax for help and errors ("srgb|gamma:G|linear"), and
    // a check returning an empty string for a valid value, otherwise what was expected.
    std::string_view text_syntax;
    std::string (*check_text)(std::string_view text) = nullptr;
    // Only meaningful with the operator's local_switch on (reinhard02's --phi needs --local):
    // views that run only the global operator (hdrtone view's page) do not offer it.
    bool local_only = false;
    // Set by param<&Struct::member>() (src/core/param_decl.hpp): writes this parameter's value
    // into the struct it is bound to; `owner` identifies that struct's type. Null for
    // parameters the pipeline or the command line read themselves.
    void (*assign)(void* params, const ParamValues& values, const ParamSpec& spec) = nullptr;
    const void* owner = nullptr;
};

// Parameter values for one run of an operator, by name. Filled with the defaults by
// default_values(), then overridden by set_param().
class ParamValues {
public:
    double number(std::string_view name) const;  // real or integer; throws if unset (auto)
    std::optional<double> optional_number(std::string_view name) const;  // nullopt: auto
    bool flag(std::string_view name) const;
    const std::string& choice(std::string_view name) const;
    // The text a value was given as ("" for defaults), for callers that need it exactly.
    const std::string& text(std::string_view name) const;

    void set_number(std::string_view name, std::optional<double> value);
    void set_choice(std::string_view name, std::string value);
    void set_text(std::string_view name, std::string text);
    // Copies every value of `other` into this one (replacing values of the same name).
    void merge(const ParamValues& other);

private:
    struct Entry {
        std::string name;
        std::optional<double> number;
        std::string text;
    };
    const Entry& find(std::string_view name) const;
    Entry& find_or_add(std::string_view name);
    std::vector<Entry> entries_;
};

// What tone_map found in its input and what an operator returns besides the image. NaN,
// infinite and negative values are all treated as 0 (operators only ever see finite values
// >= 0). The library does not print or write files: callers warn, print and write.
struct ToneMapReport {
    std::uint64_t non_finite = 0;  // NaN or +-infinity
    std::uint64_t negative = 0;    // finite and < 0
    // Operators with a global tone curve (OperatorSpec::has_curve) describe it: one line per
    // node, and a plot of it as an LDR image of the given size.
    std::string curve_table;
    std::function<Image(int width, int height)> curve_plot;
};

// A parameter `--auto` may tune, with the range it searches.
struct TunableParam {
    std::string_view name;
    double min = 0;
    double max = 1;
    bool log_scale = false;
};

// The split of an operator into statistics and a pointwise map, which streaming (file to file
// in bands of rows, src/tmo/stream.cpp) and sequences (statistics smoothed over frames,
// hdrtone/sequence.hpp) build on, and which tone_map itself uses, so the three give the same
// values by construction:
//   - pointwise operators need no statistics: apply() maps any band of rows on its own;
//   - global operators declare OperatorSpec::stats (named numbers), gather (a StatsGatherer
//     fed the rows, top to bottom, in one or more passes) and mapper (a RowMapper built from
//     the numbers, which maps bands of rows in place);
//   - local operators (and global ones whose gather returns null for the given parameters,
//     such as reinhard02 --auto-key's exact percentiles) run in memory only.
struct StatSpec {
    std::string_view name;  // "log_average"
    std::string_view help;
    // A luminance or channel value (> 0 when meaningful): a sequence smooths its logarithm.
    bool luminance = false;
};

// Gathers an operator's statistics from its input (after the pipeline's exposure), in bands of
// rows from top to bottom. Every band but the last must hold a multiple of
// stats_band_rows(width) rows: the reductions fold one partial per row chunk into a running
// total in chunk order, so any such banding gives the bits of one band holding the whole image.
class StatsGatherer {
public:
    virtual ~StatsGatherer() = default;
    virtual void add_rows(const Image& band) = 0;
    // After the last band of a pass: true when the operator needs another pass over the same
    // rows (reinhard05's response range depends on the first pass's statistics).
    virtual bool next_pass() { return false; }
    // After the last pass: the numbers, one per OperatorSpec::stats entry, in its order.
    virtual std::vector<double> finish() = 0;
    // The most the gatherer holds besides the bands it is handed, in bytes, when that grows with
    // the width (mantiuk08's windows of rows); for memory limits (tone_map_file).
    virtual std::uint64_t work_bytes() const { return 0; }
};

// Maps bands of rows (of any height) in place, from statistics fixed when it was built.
class RowMapper {
public:
    virtual ~RowMapper() = default;
    virtual void map_rows(Image& band) const = 0;
    // What the map adds to the report: operators with a tone curve (OperatorSpec::has_curve)
    // describe it (ToneMapReport::curve_table, curve_plot).
    virtual void describe(ToneMapReport&) const {}
};

// The rows of one chunk of the deterministic reductions for images `width` pixels wide.
int stats_band_rows(int width);

struct OperatorSpec {
    std::string_view name;         // command name: "clamp-gamma"
    std::string_view summary;      // one line
    std::string_view description;  // a paragraph: the formula, what it is good for
    std::string_view reference;    // the paper or the assignment section
    OutputKind output = OutputKind::display_linear;
    Scope scope = Scope::pointwise;
    // A switch that makes the operator local (reinhard02's --local); empty when none.
    std::string_view local_switch;
    bool has_curve = false;  // fills ToneMapReport::curve_table and curve_plot
    std::span<const ParamSpec> params;
    std::span<const TunableParam> tunables;
    // Generated by typed_operator (src/tmo/operator_decl.hpp): fills the operator's parameter
    // struct from `values` through `params`, then runs it. Takes the image by value and usually
    // returns the same storage, tone-mapped in place (tone_map moves its input in).
    Image (*apply)(Image image, const ParamValues& values, std::span<const ParamSpec> params,
                   ToneMapReport& report) = nullptr;
    // An upper estimate of the memory apply() needs per pixel besides its input and its result
    // (luminance planes, pyramids, copies), in bytes; checked against a memory limit before
    // the input is allocated (see tone_map_bytes_per_pixel). Peak RSS of whole runs on a
    // 0.7 Mpx image with one thread, the image and the program included, measured 18 B/px for
    // per-value operators, 22-26 for luminance operators, 30 for mantiuk08 and 38 for
    // reinhard02 --local (tests/tmo/invalid_values_test.cpp keeps the estimates above these).
    std::uint32_t work_bytes_per_pixel = 24;
    // Global operators' split (see StatsGatherer); generated by typed_split
    // (src/tmo/operator_decl.hpp). gather returns null when the parameters need the whole
    // image (the operator then runs in memory only); mapper reads stats in `stats` order.
    std::span<const StatSpec> stats;
    std::unique_ptr<StatsGatherer> (*gather)(const ParamValues& values, std::span<const ParamSpec> params,
                                             int width, int height) = nullptr;
    std::unique_ptr<RowMapper> (*mapper)(std::span<const double> stats, const ParamValues& values,
                                         std::span<const ParamSpec> params) = nullptr;
    // A time-dependent model of the operator's own, which a frame sequence drives instead of
    // smoothing `stats` (SequenceToneMapper; pattanaik00's adaptation over time): maps one
    // frame `seconds` after the previous one, the model's state carried in `state` from frame
    // to frame (empty before the first). Generated by typed_temporal (operator_decl.hpp);
    // called between the pipeline's input and output steps, like apply.
    Image (*apply_frame)(Image image, const ParamValues& values, std::span<const ParamSpec> params,
                         std::any& state, double seconds) = nullptr;
};

// The common pipeline around every operator, declared once: --exposure EV (the input is
// multiplied by 2^EV before the operator) for all of them, and --encode srgb|gamma:G|linear
// for display-linear operators only (display-encoded results are written as they are).
// tone_map() applies exposure -> op.apply -> encoding.
std::span<const ParamSpec> pipeline_params(const OperatorSpec& op);



// Every operator, in the order `hdrtone list` shows them.
std::span<const OperatorSpec* const> operators();
const OperatorSpec* find_operator(std::string_view name);
// Looks in the operator's own parameters, then in its pipeline parameters.
const ParamSpec* find_param(const OperatorSpec& op, std::string_view name);

ParamValues default_values(std::span<const ParamSpec> params);
// The defaults of the operator's own parameters and of its pipeline parameters.
ParamValues default_values(const OperatorSpec& op);
// Parses `text` as the value of `param`, checking its type and range. Throws UsageError with a
// message naming `owner` (an operator or command), the parameter and the accepted range.
void set_param(std::string_view owner, const ParamSpec& param, ParamValues& values,
               std::string_view text);
// The same for the parameter called `name` of `op`; an unknown name is a UsageError too.
void set_param(const OperatorSpec& op, ParamValues& values, std::string_view name,
               std::string_view text);
// "> 0", "[0, 1]", "any", "none|golden|punchy": for help texts and error messages.
std::string describe_range(const ParamSpec& param);
std::string describe_default(const ParamSpec& param);
std::string_view output_kind_name(OutputKind kind);

// The scope of `op` run with `values` (local when its local_switch is on).
Scope scope_of(const OperatorSpec& op, const ParamValues& values);
std::string_view scope_name(Scope scope);

// Runs `op` on `image` with `values`: the one entry point the tools use. Applies the common
// pipeline: invalid values to 0 (counted in *report), exposure, the operator, then
// (display-linear operators) the encoding; srgb and gamma results are clamped to [0, 1],
// linear results are left as the operator made them. Non-finite results are written as 0.
// Takes the image by value and works in place: pass std::move(image) when the input is not
// needed afterwards, and the whole pipeline runs without a second image.
Image tone_map(const OperatorSpec& op, Image image, const ParamValues& values,
               ToneMapReport* report = nullptr);

// Whether `op` with `values` can run as statistics + row map (ToneMapPasses): pointwise, or
// global with a split whose gather accepts these values.
bool splits(const OperatorSpec& op, const ParamValues& values);

// tone_map cut into passes over bands of rows, for images that are never whole in memory
// (streaming, src/tmo/stream.cpp) and for sequences. tone_map runs the same passes with the
// whole image as one band. Pass after pass (pointwise operators have none): read every band,
// prepare() it and gather() it, then end_pass(), until it returns false. Then for every band
// again: prepare(), map(). Bands: as StatsGatherer says (multiples of stats_band_rows(width)).
// Invalid values are counted during the first pass (for pointwise operators: the map pass);
// a band is cleaned of them when it, or (after the first pass) the image, holds any, as
// tone_map does for the whole image (the one difference: a -0 in a clean band of a pointwise
// operator's image that has invalid values elsewhere stays -0).
class ToneMapPasses {
public:
    // Throws std::logic_error unless splits(op, values).
    ToneMapPasses(const OperatorSpec& op, const ParamValues& values, int width, int height);
    ~ToneMapPasses();
    // Invalid values to 0 (counted during the first pass) and exposure, in place.
    void prepare(Image& band);
    void gather(const Image& band);
    // After every read of all rows: true when another statistics pass is needed.
    bool end_pass();
    // After the last pass: the operator's statistics (OperatorSpec::stats order; empty for
    // pointwise operators), which a caller may replace (sequence smoothing) before map().
    std::vector<double>& stats();
    // The operator and the encoding, in place; values as tone_map's result.
    void map(Image& band);
    const ToneMapReport& report() const { return report_; }
    // StatsGatherer::work_bytes of the operator's gatherer (0 for pointwise operators).
    std::uint64_t work_bytes() const;

private:
    const OperatorSpec& op_;
    ParamValues values_;
    std::unique_ptr<StatsGatherer> gatherer_;
    std::unique_ptr<RowMapper> mapper_;
    std::vector<double> stats_;
    ToneMapReport report_;
    bool first_pass_ = true;
    bool prepared_ = false;
    bool done_ = false;
};

// The memory tone_map needs per pixel of the input, in bytes: the input, the pipeline's copies
// (exposure, result, encoding) and the operator's own estimate.
std::uint64_t tone_map_bytes_per_pixel(const OperatorSpec& op);

}  // namespace hdrtone
