pub mod examples;
pub mod reference;
pub mod spec_cases;
