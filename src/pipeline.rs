//! Runs the stages of `modgen build` in order.
