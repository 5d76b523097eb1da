//! Property tests: laws of physics and of the code, each with a justified tolerance.

mod linearise;
