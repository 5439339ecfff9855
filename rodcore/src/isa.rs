//! Which instruction set the hand-vectorised loops run with, detected once
//! per solver object: the block-banded LU's panel kernels
//! (`newton::banded`) and the assembly's scaling pass (`assembly`).

/// A copy of a hot loop compiled for an instruction set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Isa {
    /// Portable code, separate multiply and subtract.
    Portable,
    /// AVX2 with fused multiply-adds (x86_64 CPUs that report both).
    Avx2Fma,
    /// The same with AVX-512F: a 28-wide row is four vector registers, not seven.
    Avx512,
}

/// The best copy this CPU can run.
pub(crate) fn detect_isa() -> Isa {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        if std::arch::is_x86_feature_detected!("avx512f") {
            return Isa::Avx512;
        }
        return Isa::Avx2Fma;
    }
    Isa::Portable
}
