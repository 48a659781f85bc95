//! Elementary functions on intervals (filled in by the expression work).
