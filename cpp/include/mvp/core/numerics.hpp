#pragma once
// Shared numerics: the chi-square quantile that sizes the navigation filters' outlier gates, and
// the bound on configuration numbers.

namespace mvp {

/// Largest magnitude of a finite configuration number: any physical quantity in SI units fits (and
/// products of two stay finite); beyond it a value is a typo or an attack (1e308 kg). The YAML
/// loader and the constructors that take such numbers directly (ThrustCurve) check it.
constexpr double kMaxConfigMagnitude = 1e9;

/// Quantile of the χ² distribution with k ∈ {1, 2, 3} degrees of freedom: x with
/// P(χ²_k ≤ x) = probability ∈ (0, 1) (bisection on the regularised lower incomplete gamma function,
/// converged to the last bit). Setup code; throws InputError (`dof`, `probability`) otherwise.
double chi_square_quantile(int dof, double probability);

}  // namespace mvp
