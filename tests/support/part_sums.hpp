#pragma once
/// @file
/// A stand-in for the processes of a body spread over several (energies::PartSums) in one
/// process: `copies` processes that each hold the same part, and one more whose step bound
/// is `other_bound`. Counts the exchanges, so a test can check how many an evaluation takes.

#include <algorithm>
#include <limits>

#include <sinew/energies/potential.hpp>

namespace sinew::testing {

class CopiesOfOnePart final : public energies::PartSums {
public:
    explicit CopiesOfOnePart(int copies, double other_bound = std::numeric_limits<double>::infinity())
        : m_copies(copies), m_other_bound(other_bound)
    {
    }
    void sum(std::span<double> values) const override
    {
        ++exchanges;
        for (double& v : values) v *= m_copies;
    }
    void add(const VecX& part, VecX& total) const override
    {
        ++exchanges;
        total += m_copies * part;
    }
    double min(double value) const override
    {
        ++exchanges;
        return std::min(value, m_other_bound);
    }
    mutable int exchanges = 0;

private:
    int m_copies;
    double m_other_bound;
};

}  // namespace sinew::testing
