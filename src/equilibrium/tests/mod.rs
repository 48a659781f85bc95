//! Tests of the equilibrium solver.
