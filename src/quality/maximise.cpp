// SPDX-License-Identifier: MIT
// A deterministic derivative-free maximiser over a small box (hdrtone/auto_tune.hpp): start
// point, cell-centred grid, then compass search. Works in unit coordinates u in [0, 1]^d, mapped
// linearly or logarithmically onto each parameter's range.

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

#include "hdrtone/auto_tune.hpp"

namespace hdrtone {

namespace {

constexpr int max_grid = 9;
constexpr double min_step = 1e-4;  // in unit coordinates: below this a search step is noise

void check(std::span<const TuneParam> params, int budget) {
    if (params.empty() || params.size() > 3) {
        throw std::invalid_argument("maximise: needs 1 to 3 parameters, got " +
                                    std::to_string(params.size()));
    }
    if (budget < 1)
        throw std::invalid_argument("maximise: the budget must be at least 1, got " +
                                    std::to_string(budget));
    for (std::size_t i = 0; i < params.size(); ++i) {
        const TuneParam& p = params[i];
        const std::string name = "maximise: parameter " + std::to_string(i) + ": ";
        if (!std::isfinite(p.min) || !std::isfinite(p.max) || !std::isfinite(p.start))
            throw std::invalid_argument(name + "min, max and start must be finite");
        if (p.min > p.max) throw std::invalid_argument(name + "min is above max");
        if (p.start < p.min || p.start > p.max)
            throw std::invalid_argument(name + "start is outside [min, max]");
        if (p.log_scale && p.min <= 0)
            throw std::invalid_argument(name + "a log-scale range needs min > 0");
    }
}

double to_value(const TuneParam& p, double u) {
    if (p.min == p.max) return p.min;
    const double v = p.log_scale
                         ? std::exp(std::log(p.min) + u * (std::log(p.max) - std::log(p.min)))
                         : p.min + u * (p.max - p.min);
    return std::clamp(v, p.min, p.max);
}

double to_unit(const TuneParam& p, double v) {
    if (p.min == p.max) return 0.5;
    const double u = p.log_scale
                         ? (std::log(v) - std::log(p.min)) / (std::log(p.max) - std::log(p.min))
                         : (v - p.min) / (p.max - p.min);
    return std::clamp(u, 0.0, 1.0);
}

class Search {
  public:
    Search(std::span<const TuneParam> params,
           const std::function<double(std::span<const double>)>& score, int budget)
        : params_(params), score_(score), budget_(budget) {}

    bool exhausted() const { return evaluations_ >= budget_; }

    // Scores the point (unit coordinates u, or the exact values when given); returns whether it
    // became the best. A point seen before is not scored again.
    bool try_point(const std::vector<double>& u, const std::vector<double>* exact = nullptr) {
        if (exhausted() || seen_.count(u)) return false;
        std::vector<double> values(params_.size());
        for (std::size_t i = 0; i < params_.size(); ++i)
            values[i] = exact ? (*exact)[i] : to_value(params_[i], u[i]);
        double s = score_(values);
        if (std::isnan(s)) s = -std::numeric_limits<double>::infinity();
        ++evaluations_;
        seen_.emplace(u, s);
        if (evaluations_ == 1 || s > best_score_) {
            best_score_ = s;
            best_u_ = u;
            best_values_ = std::move(values);
            return true;
        }
        return false;
    }

    const std::vector<double>& best_u() const { return best_u_; }
    MaximiseResult result() const { return {best_values_, best_score_, evaluations_}; }

  private:
    std::span<const TuneParam> params_;
    const std::function<double(std::span<const double>)>& score_;
    int budget_;
    int evaluations_ = 0;
    std::map<std::vector<double>, double> seen_;
    std::vector<double> best_u_, best_values_;
    double best_score_ = -std::numeric_limits<double>::infinity();
};

}  // namespace

MaximiseResult maximise_detailed(std::span<const TuneParam> params,
                                 const std::function<double(std::span<const double>)>& score,
                                 int budget) {
    check(params, budget);
    const int d = static_cast<int>(params.size());
    Search search(params, score, budget);

    // 1. The start point, with its exact values.
    std::vector<double> start_values(params.size()), start_u(params.size());
    for (int i = 0; i < d; ++i) {
        start_values[i] = params[i].start;
        start_u[i] = to_unit(params[i], params[i].start);
    }
    search.try_point(start_u, &start_values);

    // 2. A cell-centred grid of n^d points, first parameter slowest.
    int n = 1;
    auto power = [d](int base) {
        int p = 1;
        for (int i = 0; i < d; ++i) p *= base;
        return p;
    };
    while (n < max_grid && power(n + 1) <= (budget - 1) / 2) ++n;
    if (power(n) <= (budget - 1) / 2) {
        std::vector<int> index(params.size(), 0);
        for (int point = 0; point < power(n); ++point) {
            int rest = point;
            for (int i = d - 1; i >= 0; --i) {
                index[i] = rest % n;
                rest /= n;
            }
            std::vector<double> u(params.size());
            for (int i = 0; i < d; ++i) u[i] = (index[i] + 0.5) / n;
            search.try_point(u);
        }
    }

    // 3. Compass search from the best point.
    double step = 0.5 / n;
    while (!search.exhausted() && step >= min_step) {
        bool moved = false;
        for (int i = 0; i < d && !search.exhausted(); ++i) {
            for (double direction : {1.0, -1.0}) {
                std::vector<double> u = search.best_u();
                const double next = std::clamp(u[i] + direction * step, 0.0, 1.0);
                if (next == u[i]) continue;
                u[i] = next;
                if (search.try_point(u)) {
                    moved = true;
                    break;
                }
            }
        }
        if (!moved) step /= 2;
    }
    return search.result();
}

std::vector<double> maximise(std::span<const TuneParam> params,
                             const std::function<double(std::span<const double>)>& score,
                             int budget) {
    return maximise_detailed(params, score, budget).values;
}

}  // namespace hdrtone
