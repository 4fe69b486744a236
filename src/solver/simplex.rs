//! PLACEHOLDER — dense bounded simplex kernel, being implemented (see helper task).
