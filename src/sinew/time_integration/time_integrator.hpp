#pragma once
/// @file
/// A time-stepping scheme: advances a State by one step of size h. Implicit schemes turn the
/// step into an Objective and minimize it; explicit ones evaluate forces.

#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <sinew/common/error.hpp>
#include <sinew/optimization/settings.hpp>
#include <sinew/time_integration/mechanical_system.hpp>
#include <sinew/time_integration/state.hpp>

namespace sinew::time_integration {

/// A 3#V vector made whole: every vertex's entries, where a process holds some alone.
using WholeVector = std::function<VecX(const VecX&)>;

class TimeIntegrator {
public:
    virtual ~TimeIntegrator() = default;

    virtual std::string_view name() const = 0;
    virtual bool is_implicit() const = 0;
    /// Order of accuracy in time (0 for quasi-static).
    virtual int order() const = 0;
    /// Advances `state` from t to t + h. On DIVERGED the state is left unchanged.
    virtual StepReport step(const MechanicalSystem& system, State& state, double h) = 0;

    /// What the scheme remembers of earlier steps (BDF2's previous states, Newmark's
    /// acceleration), as bytes, so that a checkpointed run resumes bit-identically; empty for
    /// schemes that start every step afresh.
    std::string save_history() const { return save_history(WholeVector()); }
    /// The same with each 3#V vector made whole by `whole` first (null: as it is): a process
    /// that holds some vertices alone writes the whole body's history (Simulation's
    /// checkpoints; `whole` may be collective, and is called for the same vectors in the same
    /// order on every process).
    virtual std::string save_history(const WholeVector& /*whole*/) const { return {}; }
    /// Restores what save_history() returned, from a scheme of the same name on the same model.
    /// Throws Error when the bytes do not fit (another scheme, another mesh, a damaged file).
    virtual void load_history(std::string_view history)
    {
        if (!history.empty()) throw Error("this integrator keeps no history, but the checkpoint has one");
    }
};

/// Bytes of a history blob: doubles, ints and vectors in native byte order (a checkpoint is
/// resumed on the machine kind that wrote it).
class HistoryWriter {
public:
    /// @param whole  applied to every non-empty vector before it is written (null: none)
    explicit HistoryWriter(const WholeVector& whole = {}) : m_whole(whole) {}
    HistoryWriter& number(double v) { return raw(&v, sizeof v); }
    HistoryWriter& integer(std::int64_t v) { return raw(&v, sizeof v); }
    HistoryWriter& vector(const VecX& v)
    {
        if (m_whole && v.size() > 0) return written(m_whole(v));
        return written(v);
    }
    HistoryWriter& state(const State& s) { return vector(s.q).vector(s.v).number(s.t); }
    const std::string& bytes() const { return m_bytes; }

private:
    HistoryWriter& written(const VecX& v)
    {
        integer(v.size());
        return raw(v.data(), sizeof(double) * static_cast<std::size_t>(v.size()));
    }
    HistoryWriter& raw(const void* p, std::size_t n)
    {
        m_bytes.append(static_cast<const char*>(p), n);
        return *this;
    }
    WholeVector m_whole;
    std::string m_bytes;
};

/// Reads what a HistoryWriter wrote, in the same order; throws Error past the end.
class HistoryReader {
public:
    explicit HistoryReader(std::string_view bytes) : m_bytes(bytes) {}
    double number() { return take<double>(); }
    std::int64_t integer() { return take<std::int64_t>(); }
    VecX vector()
    {
        const std::int64_t n = integer();
        if (n < 0 || static_cast<std::uint64_t>(n) > (m_bytes.size() - m_pos) / sizeof(double))
            throw Error("integrator history: a vector runs past the end of the data");
        VecX v(n);
        std::memcpy(v.data(), m_bytes.data() + m_pos, sizeof(double) * static_cast<std::size_t>(n));
        m_pos += sizeof(double) * static_cast<std::size_t>(n);
        return v;
    }
    State state()
    {
        State s;
        s.q = vector();
        s.v = vector();
        s.t = number();
        return s;
    }
    /// Throws unless every byte was read.
    void finish() const
    {
        if (m_pos != m_bytes.size()) throw Error("integrator history: unexpected bytes at the end");
    }

private:
    template <typename T>
    T take()
    {
        if (m_bytes.size() - m_pos < sizeof(T)) throw Error("integrator history: truncated");
        T v;
        std::memcpy(&v, m_bytes.data() + m_pos, sizeof(T));
        m_pos += sizeof(T);
        return v;
    }
    std::string_view m_bytes;
    std::size_t m_pos = 0;
};

/// Names accepted by make_integrator(): backward_euler, bdf2, newmark, implicit_midpoint,
/// quasi_static, forward_euler, symplectic_euler.
std::vector<std::string> available_integrators();

/// Options of the integrators that need them.
struct IntegratorOptions {
    optimization::OptimizerSettings optimizer;
    /// Backward Euler's initial guess: "previous" (q̇ᵗ) or "zero".
    std::string initial_guess = "previous";
    /// Quasi-static: the first solve ramps the loads in this many equal increments.
    int load_increments = 1;
    /// Newmark's parameters (¼, ½: the trapezoidal rule).
    double newmark_beta = 0.25;
    double newmark_gamma = 0.5;
};

/// Throws Error listing the available names if unknown.
std::unique_ptr<TimeIntegrator> make_integrator(std::string_view name, const IntegratorOptions& options);

/// True when the state is finite and no vertex has moved more than 10³·L from rest: the test
/// explicit schemes use to call a run diverged (on a body spread over processes, on every
/// process alike: state_within).
bool state_is_sane(const MechanicalSystem& system, const State& state);

/// state_is_sane(system, next), or false with `report` marked DIVERGED ("the state became
/// non-finite or ran away"): how the implicit schemes vet the state a solve leads to.
bool accept_if_sane(const MechanicalSystem& system, const State& next, StepReport& report);

}  // namespace sinew::time_integration
