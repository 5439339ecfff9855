//! Which instruction set the vector code runs with, detected once per
//! process and carried as a proof: the block-banded LU's panel kernels
//! (`newton::banded`) and the assembly's scaling pass (`assembly`) take an
//! [`Isa`], which only [`detect_isa`] gives; the generated kernels' vector
//! copies take a [`Simd`], which only [`Simd::detect`] gives. Neither can be
//! made for a level the CPU lacks.

/// A copy of a hot loop compiled for an instruction set.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum IsaLevel {
    /// Portable code, separate multiply and subtract.
    Portable,
    /// AVX2 with fused multiply-adds (x86_64 CPUs that report both).
    Avx2Fma,
    /// The same with AVX-512F: a 28-wide row is four vector registers, not seven.
    Avx512,
}

/// Proof that this CPU runs the instructions of an [`IsaLevel`], for the
/// hand-vectorised loops: the only constructor is [`detect_isa`], which asks
/// the CPU (once per process), so a loop given an `Isa` may run the copy of
/// its level, and no code can hand it a level the CPU lacks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Isa(IsaLevel);

impl Isa {
    /// The level this proof is for.
    pub(crate) fn level(self) -> IsaLevel {
        self.0
    }

    /// This proof lowered to at most `level` (a CPU that runs a level runs
    /// every lower one).
    pub(crate) fn at_most(self, level: IsaLevel) -> Isa {
        Isa(self.0.min(level))
    }
}

/// The best copy this CPU can run, detected on the first call and remembered.
pub(crate) fn detect_isa() -> Isa {
    static LEVEL: std::sync::OnceLock<IsaLevel> = std::sync::OnceLock::new();
    Isa(*LEVEL.get_or_init(|| {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                return IsaLevel::Avx512;
            }
            return IsaLevel::Avx2Fma;
        }
        IsaLevel::Portable
    }))
}

/// A vector level the generated kernels have a copy for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum SimdLevel {
    /// No vector copy: portable code only (every CPU).
    Portable,
    /// AVX: 256-bit vectors, 16 registers.
    Avx,
    /// AVX with AVX-512F and AVX-512VL: 32 vector registers.
    Avx512,
}

/// Proof that this CPU runs the instructions of a [`SimdLevel`]: what the
/// generated kernels' block and lane functions take to pick their copy.
///
/// The only constructor that gives a level above [`SimdLevel::Portable`] is
/// [`Simd::detect`], which asks the CPU (once per process), so a kernel given
/// a `Simd` may run the copy compiled for its level without checking the CPU
/// again, and no safe code can hand it a level the CPU lacks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Simd(SimdLevel);

impl Simd {
    /// The portable level, valid on every CPU.
    pub const PORTABLE: Simd = Simd(SimdLevel::Portable);

    /// The best level this CPU runs, detected on the first call and
    /// remembered.
    pub fn detect() -> Simd {
        static LEVEL: std::sync::OnceLock<SimdLevel> = std::sync::OnceLock::new();
        Simd(*LEVEL.get_or_init(detect_level))
    }

    /// The level this proof is for.
    pub fn level(self) -> SimdLevel {
        self.0
    }

    /// This proof lowered to at most `level` (a CPU that runs a level runs
    /// every lower one): to run a lower copy on purpose, as the tests do.
    pub fn at_most(self, level: SimdLevel) -> Simd {
        Simd(self.0.min(level))
    }
}

/// The CPU's best [`SimdLevel`].
fn detect_level() -> SimdLevel {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        if std::arch::is_x86_feature_detected!("avx512f")
            && std::arch::is_x86_feature_detected!("avx512vl")
        {
            return SimdLevel::Avx512;
        }
        return SimdLevel::Avx;
    }
    SimdLevel::Portable
}

#[cfg(test)]
mod tests {
    use super::{Simd, SimdLevel};

    #[test]
    fn a_simd_proof_is_only_ever_lowered() {
        let detected = Simd::detect();
        assert_eq!(Simd::detect(), detected, "detected once, the same after");
        assert_eq!(Simd::PORTABLE.level(), SimdLevel::Portable);
        for level in [SimdLevel::Portable, SimdLevel::Avx, SimdLevel::Avx512] {
            let lowered = detected.at_most(level);
            assert!(lowered.level() <= level && lowered.level() <= detected.level());
            // Raising is not possible: at most the detected level again.
            assert_eq!(lowered.at_most(SimdLevel::Avx512).level(), lowered.level());
        }
    }
}
