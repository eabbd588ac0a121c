//! Stub: FPU instructions for hard-float ARM.
