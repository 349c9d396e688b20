#pragma once
// Shared numerics: the chi-square quantile that sizes the navigation filters' outlier gates.

namespace mvp {

/// Quantile of the χ² distribution with k ∈ {1, 2, 3} degrees of freedom: x with
/// P(χ²_k ≤ x) = probability ∈ (0, 1) (bisection on the regularised lower incomplete gamma function,
/// converged to the last bit). Setup code; throws InputError (`dof`, `probability`) otherwise.
double chi_square_quantile(int dof, double probability);

}  // namespace mvp
