//! polyroll-benches: criterion benchmarks only; see `benches/`.
