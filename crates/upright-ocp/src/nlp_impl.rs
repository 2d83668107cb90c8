//! A transcription seen as an [`Nlp`].

use crate::functions::OcpFunctions;
use crate::nlp::Nlp;
use crate::transcription::Transcription;

impl<F: OcpFunctions> Nlp for Transcription<F> {
    fn num_variables(&self) -> usize {
        Transcription::num_variables(self)
    }
    fn num_constraints(&self) -> usize {
        Transcription::num_constraints(self)
    }
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        self.variable_bounds_into(lower, upper)
    }
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        self.constraint_bounds_into(lower, upper)
    }
    fn objective(&self, x: &[f64]) -> Option<f64> {
        self.objective_value(x)
    }
    fn gradient(&self, x: &[f64], grad: &mut [f64]) -> bool {
        self.objective_gradient(x, grad)
    }
    fn constraints(&self, x: &[f64], g: &mut [f64]) -> bool {
        self.constraint_values(x, g)
    }
    fn jacobian_structure(&self) -> (&[usize], &[usize]) {
        self.jacobian_pattern()
    }
    fn jacobian_values(&self, x: &[f64], vals: &mut [f64]) -> bool {
        self.jacobian_into(x, vals)
    }
    fn hessian_structure(&self) -> (&[usize], &[usize]) {
        self.hessian_pattern()
    }
    fn hessian_values(&self, x: &[f64], obj_factor: f64, lambda: &[f64], vals: &mut [f64]) -> bool {
        self.hessian_into(x, obj_factor, lambda, vals)
    }
}
