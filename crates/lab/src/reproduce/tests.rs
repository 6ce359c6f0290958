//! Unit tests of the experiment files, the layouts and the reference values.
