// Four f64 lanes (x86_64) for the generated kernels' lane copies (`set_block_lanes`,
// `residual_lanes`): one element per lane, so four elements' kernels run in
// one pass of vector instructions. This file is not compiled into rodgen; it
// is copied verbatim into the generated file as `mod lanes`.
//
// Every operation is the IEEE operation of the scalar kernels, lane by lane
// (no fused multiply-add is formed: Rust does not contract), so each lane
// computes the bits of the scalar kernel on that lane's inputs. The
// operations are the AVX intrinsics, not per-lane arrays: LLVM's vectoriser
// finds no seed in stores that go to four different blocks and leaves an
// array version scalar.
//
// Soundness: an `F64x4` value is a proof that the CPU has AVX. Its only
// constructors from plain numbers are `unsafe` (`gather`, and the `Lane`
// conversion that the pair stores and guarded primitives take), so safe
// code cannot make one, and every safe operation on it starts from one.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// Number of lanes: elements evaluated at once.
pub const LANES: usize = 4;

/// One value per lane, a 256-bit vector. The lane copies are compiled with
/// AVX-512 or with AVX and run only on CPUs that have it (their entry points
/// take a `rodcore::kernel::Simd`), so every operation below inlines to one
/// vector instruction. (Without AVX the lane entry points run the scalar
/// kernel lane by lane; off x86_64 this module is not compiled.)
///
/// No safe function makes an `F64x4` from plain numbers: holding one means
/// the CPU has AVX (see the module's soundness note).
#[derive(Clone, Copy)]
pub struct F64x4(Repr);

type Repr = std::arch::x86_64::__m256d;

impl F64x4 {
    /// Lane `l` is `v[l]` (private: only called where an `F64x4` already
    /// exists, or from an `unsafe` constructor).
    #[inline(always)]
    fn new(v: [f64; LANES]) -> F64x4 {
        // SAFETY: `[f64; 4]` and `__m256d` have the same size and every bit
        // pattern is valid for both.
        F64x4(unsafe { std::mem::transmute::<[f64; LANES], Repr>(v) })
    }

    /// The lanes as an array.
    #[inline(always)]
    pub fn lanes(self) -> [f64; LANES] {
        // SAFETY: as in `new`.
        unsafe { std::mem::transmute::<Repr, [f64; LANES]>(self.0) }
    }

    /// Input `i` of each lane's input array.
    ///
    /// # Safety
    /// The CPU must have AVX (the value's operations are AVX instructions).
    #[inline(always)]
    pub unsafe fn gather<const N: usize>(v: &[&[f64; N]; LANES], i: usize) -> F64x4 {
        F64x4::new([v[0][i], v[1][i], v[2][i], v[3][i]])
    }
}

/// A lane value or a constant for every lane: what the pair stores and the
/// guarded primitives take.
pub trait Lane: Copy {
    /// The value in every lane.
    ///
    /// # Safety
    /// The CPU must have AVX.
    unsafe fn lane(self) -> F64x4;
}

impl Lane for F64x4 {
    #[inline(always)]
    unsafe fn lane(self) -> F64x4 {
        self
    }
}

impl Lane for f64 {
    #[inline(always)]
    unsafe fn lane(self) -> F64x4 {
        F64x4::new([self; LANES])
    }
}

/// `block[l][i]` and `block[l][i + 1]` set to lane `l` of `a` and `b`, `i`
/// even: two unpacks and four 16-byte stores for eight values, where single
/// stores took eight (the lane copies' time went to their stores). A
/// position a kernel does not write is given `+0.0`: the lane copies store
/// onto a block that is zero off their pattern.
///
/// # Safety
/// The CPU must have AVX.
#[inline(always)]
pub unsafe fn store_pair<const N: usize>(block: &mut [&mut [f64; N]; LANES], i: usize, a: impl Lane, b: impl Lane) {
    use std::arch::x86_64::*;
    // SAFETY: the caller's guarantee.
    let (a, b) = unsafe { (a.lane().0, b.lane().0) };
    // SAFETY: AVX, the caller's guarantee; every pointer is to two in-bounds
    // values (`[i..i + 2]` is checked).
    unsafe {
        let lo = _mm256_unpacklo_pd(a, b);
        let hi = _mm256_unpackhi_pd(a, b);
        _mm_storeu_pd(block[0][i..i + 2].as_mut_ptr(), _mm256_castpd256_pd128(lo));
        _mm_storeu_pd(block[1][i..i + 2].as_mut_ptr(), _mm256_castpd256_pd128(hi));
        _mm_storeu_pd(block[2][i..i + 2].as_mut_ptr(), _mm256_extractf128_pd::<1>(lo));
        _mm_storeu_pd(block[3][i..i + 2].as_mut_ptr(), _mm256_extractf128_pd::<1>(hi));
    }
}

/// Lane `l` of `a` and `b` added to `dst[l][i]` and `dst[l][i + 1]`, `i`
/// even (residual rows, block entries). A position a kernel does not write
/// is given `-0.0`, which adds nothing to any value (`+0.0` would turn a
/// `-0.0` into `+0.0`).
///
/// # Safety
/// The CPU must have AVX.
#[inline(always)]
pub unsafe fn add_pair<const N: usize>(dst: &mut [&mut [f64; N]; LANES], i: usize, a: impl Lane, b: impl Lane) {
    use std::arch::x86_64::*;
    // SAFETY: the caller's guarantee.
    let (a, b) = unsafe { (a.lane().0, b.lane().0) };
    // SAFETY: as in `store_pair`.
    unsafe {
        let lo = _mm256_unpacklo_pd(a, b);
        let hi = _mm256_unpackhi_pd(a, b);
        let halves = [
            _mm256_castpd256_pd128(lo),
            _mm256_castpd256_pd128(hi),
            _mm256_extractf128_pd::<1>(lo),
            _mm256_extractf128_pd::<1>(hi),
        ];
        for (r, v) in dst.iter_mut().zip(halves) {
            let at = r[i..i + 2].as_mut_ptr();
            _mm_storeu_pd(at, _mm_add_pd(_mm_loadu_pd(at), v));
        }
    }
}

/// Each lane's first `N` parameters (the scalar kernels' `&p[..N]`, with the
/// same panic on a short slice).
#[inline(always)]
pub fn params<const N: usize>(p: [&[f64]; LANES]) -> [&[f64; N]; LANES] {
    p.map(|p| match p.first_chunk::<N>() {
        Some(c) => c,
        None => panic!("kernel parameters: {} given, {} read", p.len(), N),
    })
}

macro_rules! lanewise {
    ($tr:ident, $f:ident, $op:tt, $intr:ident) => {
        impl $tr for F64x4 {
            type Output = F64x4;
            #[inline(always)]
            fn $f(self, o: F64x4) -> F64x4 {
                // SAFETY: an `F64x4` exists, so the CPU has AVX (the
                // module's soundness note); the lane copies are compiled
                // with it, so the intrinsic inlines to one instruction.
                F64x4(unsafe { std::arch::x86_64::$intr(self.0, o.0) })
            }
        }
        impl $tr<F64x4> for f64 {
            type Output = F64x4;
            #[inline(always)]
            fn $f(self, o: F64x4) -> F64x4 {
                F64x4::new([self; LANES]) $op o
            }
        }
        impl $tr<f64> for F64x4 {
            type Output = F64x4;
            #[inline(always)]
            fn $f(self, o: f64) -> F64x4 {
                self $op F64x4::new([o; LANES])
            }
        }
    };
}

lanewise!(Add, add, +, _mm256_add_pd);
lanewise!(Sub, sub, -, _mm256_sub_pd);
lanewise!(Mul, mul, *, _mm256_mul_pd);
lanewise!(Div, div, /, _mm256_div_pd);

impl Neg for F64x4 {
    type Output = F64x4;
    #[inline(always)]
    fn neg(self) -> F64x4 {
        // Flipping the sign bit is what scalar `-x` does (also for zeros and
        // NaN). SAFETY: as for the arithmetic above.
        F64x4(unsafe {
            std::arch::x86_64::_mm256_xor_pd(self.0, std::arch::x86_64::_mm256_set1_pd(-0.0))
        })
    }
}

impl F64x4 {
    /// `f` lane by lane.
    #[inline(always)]
    pub fn map(self, f: impl Fn(f64) -> f64) -> F64x4 {
        F64x4::new(self.lanes().map(f))
    }

    /// `f` lane by lane, over two arguments.
    #[inline(always)]
    pub fn zip_map(self, o: F64x4, f: impl Fn(f64, f64) -> f64) -> F64x4 {
        let (a, b) = (self.lanes(), o.lanes());
        F64x4::new(std::array::from_fn(|l| f(a[l], b[l])))
    }

    /// The correctly rounded square root, as `f64::sqrt`.
    #[inline(always)]
    pub fn sqrt(self) -> F64x4 {
        // SAFETY: as for the arithmetic.
        F64x4(unsafe { std::arch::x86_64::_mm256_sqrt_pd(self.0) })
    }

    /// The sign bit cleared, as `f64::abs`.
    #[inline(always)]
    pub fn abs(self) -> F64x4 {
        use std::arch::x86_64::*;
        // SAFETY: as for the arithmetic.
        F64x4(unsafe { _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0) })
    }

    // The transcendental functions call the scalar ones lane by lane: the
    // same library function, so the same bits.
    #[inline(always)]
    pub fn exp(self) -> F64x4 {
        self.map(f64::exp)
    }
    #[inline(always)]
    pub fn sin(self) -> F64x4 {
        self.map(f64::sin)
    }
    #[inline(always)]
    pub fn cos(self) -> F64x4 {
        self.map(f64::cos)
    }
    #[inline(always)]
    pub fn sinh(self) -> F64x4 {
        self.map(f64::sinh)
    }
    #[inline(always)]
    pub fn cosh(self) -> F64x4 {
        self.map(f64::cosh)
    }
    #[inline(always)]
    pub fn tanh(self) -> F64x4 {
        self.map(f64::tanh)
    }
    #[inline(always)]
    pub fn powi(self, n: i32) -> F64x4 {
        self.map(|v| v.powi(n))
    }
    #[inline(always)]
    pub fn atan2(self, x: impl Lane) -> F64x4 {
        // SAFETY: `self` exists, so the CPU has AVX.
        self.zip_map(unsafe { x.lane() }, f64::atan2)
    }
}

// The guarded primitives of `support`, lane by lane (the same branches).
// Each may be given constants only, so each is `unsafe`: the CPU must have
// AVX.
#[inline(always)]
pub unsafe fn sgn(x: impl Lane) -> F64x4 {
    // SAFETY: the caller's guarantee.
    unsafe { x.lane() }.map(super::support::sgn)
}
#[inline(always)]
pub unsafe fn step(x: impl Lane) -> F64x4 {
    // SAFETY: the caller's guarantee.
    unsafe { x.lane() }.map(super::support::step)
}
#[inline(always)]
pub unsafe fn guard_div(a: impl Lane, b: impl Lane) -> F64x4 {
    // SAFETY: the caller's guarantee.
    unsafe { a.lane().zip_map(b.lane(), super::support::guard_div) }
}
#[inline(always)]
pub unsafe fn atan_ratio(s: impl Lane, w: impl Lane) -> F64x4 {
    // SAFETY: the caller's guarantee.
    unsafe { s.lane().zip_map(w.lane(), super::support::atan_ratio) }
}
#[inline(always)]
pub unsafe fn atan_ratio_ds(s: impl Lane, w: impl Lane) -> F64x4 {
    // SAFETY: the caller's guarantee.
    unsafe { s.lane().zip_map(w.lane(), super::support::atan_ratio_ds) }
}
