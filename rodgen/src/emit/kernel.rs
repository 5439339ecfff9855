//! One kernel as a module: its metadata (`NAME`, `PARAMS`, `NNZ`, `PATTERN`) and
//! two functions, `eval` (residual and Jacobian sharing one schedule of
//! temporaries) and `residual` (the residual alone, for line searches).

use super::expr::{Names, definition, tokens};
use crate::cse::schedule;
use crate::expr::{Id, Node};
use crate::kernel::{Family, Kernel};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};

fn ident(s: &str) -> Ident {
    Ident::new(s, Span::call_site())
}

/// The body shared by both functions: input and parameter bindings, then the
/// temporaries needed by `roots`, in schedule order.
///
/// With `lanes`, every input and parameter is an `F64x4` gathered from the
/// four lanes' arrays (`x: [&[f64; #ni]; 4]`, `p: [&[f64; N]; 4]`), and so is
/// every temporary: the same expressions, over lanes.
fn prelude(k: &Kernel, roots: &[Id], lanes: bool) -> (TokenStream, Names, bool) {
    let g = &k.graph;
    let s = schedule(g, roots);
    let mut names = Names::new(g.len());
    let inputs = k.family.input_names();
    let mut binds = Vec::new();
    let mut uses_params = false;
    for i in 0..g.len() {
        let id = Id(i as u32);
        if !s.reachable[i] {
            continue;
        }
        match g.node(id) {
            Node::Var(v) => {
                let n = &inputs[v as usize];
                names.set(id, n);
                let (name, idx) = (ident(n), Literal::usize_unsuffixed(v as usize));
                binds.push(if lanes {
                    quote!(let #name = F64x4::gather(&x, #idx);)
                } else {
                    quote!(let #name = x[#idx];)
                });
            }
            Node::Param(p) => {
                let n = k.params[p as usize].name;
                names.set(id, n);
                let (name, idx) = (ident(n), Literal::usize_unsuffixed(p as usize));
                binds.push(if lanes {
                    quote!(let #name = F64x4::gather(&p, #idx);)
                } else {
                    quote!(let #name = p[#idx];)
                });
                uses_params = true;
            }
            _ => {}
        }
    }
    let temp_names = temp_names(k);
    let mut lets = Vec::new();
    for &t in &s.temps {
        let (def, _) = definition(g, t, &names);
        let name = &temp_names[t.index()];
        let name = ident(
            name.as_deref()
                .unwrap_or_else(|| panic!("{}: unnamed temporary", k.name)),
        );
        lets.push(quote!(let #name = #def;));
        names.set(t, &name.to_string());
    }
    (quote!(#(#binds)* #(#lets)*), names, uses_params)
}

/// The name of every temporary of the kernel's full schedule (residual and
/// Jacobian; every other schedule's temporaries are among them): `t` and
/// three base-62 digits of a hash of the node's expression (its operation,
/// constants, input and parameter indices, and its operands' hashes), so a
/// temporary keeps its name when the model changes elsewhere and a change
/// to the model shows up in the emitted code as the lines it changes. Two
/// temporaries with the same digits are told apart by taking the next free
/// digits, in schedule order.
fn temp_names(k: &Kernel) -> Vec<Option<String>> {
    let g = &k.graph;
    let roots: Vec<Id> = k
        .residual
        .iter()
        .copied()
        .chain(k.jacobian.iter().map(|e| e.value))
        .collect();
    let s = schedule(g, &roots);
    let hashes = expression_hashes(g);
    const DIGITS: &[u8] = b"0123456789abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ";
    const SPACE: u64 = 62 * 62 * 62;
    let spell = |mut v: u64| {
        let mut name = String::from("t");
        for _ in 0..3 {
            name.push(char::from(DIGITS[(v % 62) as usize]));
            v /= 62;
        }
        name
    };
    let mut taken: std::collections::HashSet<String> = k
        .family
        .input_names()
        .into_iter()
        .chain(k.params.iter().map(|p| p.name.to_string()))
        .collect();
    let mut out = vec![None; g.len()];
    for &t in &s.temps {
        let mut v = hashes[t.index()] % SPACE;
        let name = loop {
            let name = spell(v);
            if taken.insert(name.clone()) {
                break name;
            }
            v = (v + 1) % SPACE;
        };
        out[t.index()] = Some(name);
    }
    out
}

/// A 64-bit FNV-1a hash of each node's expression tree (not of its id).
fn expression_hashes(g: &crate::expr::Graph) -> Vec<u64> {
    let mut hashes: Vec<u64> = Vec::with_capacity(g.len());
    for i in 0..g.len() {
        let node = g.node(Id(i as u32));
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        let mut mix = |v: u64| {
            for b in v.to_le_bytes() {
                h ^= u64::from(b);
                h = h.wrapping_mul(0x0000_0100_0000_01b3);
            }
        };
        use Node::*;
        let (tag, extra): (u64, u64) = match node {
            Const(bits) => (0, bits),
            Var(v) => (1, u64::from(v)),
            Param(p) => (2, u64::from(p)),
            Add(..) => (3, 0),
            Sub(..) => (4, 0),
            Mul(..) => (5, 0),
            Div(..) => (6, 0),
            Neg(_) => (7, 0),
            Powi(_, n) => (8, n as u32 as u64),
            Sqrt(_) => (9, 0),
            Sin(_) => (10, 0),
            Cos(_) => (11, 0),
            Exp(_) => (12, 0),
            Cosh(_) => (13, 0),
            Sinh(_) => (14, 0),
            Tanh(_) => (15, 0),
            Abs(_) => (16, 0),
            Atan2(..) => (17, 0),
            Sign(_) => (18, 0),
            Step(_) => (19, 0),
            AtanRatio(..) => (20, 0),
            AtanRatioDs(..) => (21, 0),
            MagMul(..) => (22, 0),
            GuardDiv(..) => (23, 0),
        };
        mix(tag);
        mix(extra);
        for ch in node.children() {
            mix(hashes[ch.index()]);
        }
        hashes.push(h);
    }
    hashes
}

/// A family's input count, row count and dense block size, as literals.
fn shape(family: Family) -> (Literal, Literal, Literal) {
    let (ni, nr) = (family.inputs(), family.rows());
    let lit = Literal::usize_unsuffixed;
    (lit(ni), lit(nr), lit(ni * nr))
}

/// `#[doc]` attributes, one per line (each line as a `///` comment's text).
fn doc_lines(lines: &[&str]) -> TokenStream {
    quote!(#(#[doc = #lines])*)
}

/// An element block function `name` (`add_block`, `set_block`): the entry
/// point, which runs its AVX-512 copy where its `Simd` proves the CPU has
/// it, that copy, and the one body both compile (`body`, the residual, then
/// `stmts`, the block's entries).
fn block_fn(
    name: &str,
    doc: TokenStream,
    avx_doc: TokenStream,
    body: &TokenStream,
    stmts: &[TokenStream],
) -> TokenStream {
    let entry = format_ident!("{}", name);
    let avx = format_ident!("{}_avx512", name);
    let inner = format_ident!("{}_body", name);
    let (ni, nr, nb) = shape(Family::Element);
    quote! {
        #doc
        pub fn #entry(simd: rodcore::kernel::Simd, x: &[f64; #ni], p: &[f64], res: &mut [f64; #nr], block: &mut [f64; #nb]) {
            #[cfg(target_arch = "x86_64")]
            if simd.level() == rodcore::kernel::SimdLevel::Avx512 {
                // SAFETY: a `Simd` at this level proves the CPU has the
                // features the copy is compiled for.
                return unsafe { #avx(x, p, res, block) };
            }
            let _ = simd;
            #inner(x, p, res, block)
        }
        #avx_doc
        ///
        /// # Safety
        /// The CPU must have AVX-512F and AVX-512VL.
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx512f,avx512vl")]
        unsafe fn #avx(x: &[f64; #ni], p: &[f64], res: &mut [f64; #nr], block: &mut [f64; #nb]) {
            #inner(x, p, res, block)
        }
        #[inline(always)]
        fn #inner(x: &[f64; #ni], p: &[f64], res: &mut [f64; #nr], block: &mut [f64; #nb]) {
            #body
            #(#stmts)*
        }
    }
}

/// What a lane function writes.
#[derive(Clone, Copy, PartialEq)]
enum LaneMode {
    /// Residual added, block entries stored (`set_block_lanes`).
    Set,
    /// Residual added, block entries added (`add_block_lanes`).
    Add,
    /// Residual added (`residual_lanes`).
    Residual,
}

/// A lane function `name`: the entry point, which runs the copy for the
/// level its `Simd` proves (AVX-512, else AVX), else `scalar` (`set_block`,
/// `add_block`, `residual`) lane by lane; the two copies; and their body, an
/// `unsafe fn` (it builds `F64x4` values, whose operations are AVX
/// instructions).
fn lanes_fn(
    name: &str,
    scalar: &str,
    doc: TokenStream,
    body: &TokenStream,
    mode: LaneMode,
) -> TokenStream {
    let entry = format_ident!("{}", name);
    let scalar = format_ident!("{}", scalar);
    let avx = format_ident!("{}_avx512", name);
    let inner = format_ident!("{}_body", name);
    let (ni, nr, nb) = shape(Family::Element);
    let (block_param, block_arg, block_bind, fallback) = if mode != LaneMode::Residual {
        (
            quote!(, block: [&mut [f64; #nb]; LANES]),
            quote!(, block),
            quote!(#[allow(unused_mut)] let mut block = block;),
            quote! {
                for (l, b) in block.into_iter().enumerate() {
                    #scalar(simd, x[l], p[l], &mut res[l], b);
                }
            },
        )
    } else {
        (
            quote!(),
            quote!(),
            quote!(),
            quote! {
                let _ = simd;
                for l in 0..LANES {
                    #scalar(x[l], p[l], &mut res[l]);
                }
            },
        )
    };
    let avx_copy = format_ident!("{}_avx", name);
    quote! {
        #doc
        pub fn #entry(simd: rodcore::kernel::Simd, x: [&[f64; #ni]; LANES], p: [&[f64]; LANES], res: &mut [[f64; #nr]; LANES] #block_param) {
            #[cfg(target_arch = "x86_64")]
            match simd.level() {
                // SAFETY: a `Simd` at a level proves the CPU has the
                // features of that level's copy.
                rodcore::kernel::SimdLevel::Avx512 => return unsafe { #avx(x, p, res #block_arg) },
                rodcore::kernel::SimdLevel::Avx => return unsafe { #avx_copy(x, p, res #block_arg) },
                rodcore::kernel::SimdLevel::Portable => {}
            }
            // The same bits, one lane at a time.
            #fallback
        }
        /// The body compiled with AVX-512 (32 vector registers: fewer spills).
        ///
        /// # Safety
        /// The CPU must have AVX-512F and AVX-512VL.
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx512f,avx512vl")]
        unsafe fn #avx(x: [&[f64; #ni]; LANES], p: [&[f64]; LANES], res: &mut [[f64; #nr]; LANES] #block_param) {
            // SAFETY: AVX-512F includes AVX.
            unsafe { #inner(x, p, res #block_arg) }
        }
        /// The body compiled with AVX (16 vector registers), for CPUs
        /// without AVX-512.
        ///
        /// # Safety
        /// The CPU must have AVX.
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx")]
        unsafe fn #avx_copy(x: [&[f64; #ni]; LANES], p: [&[f64]; LANES], res: &mut [[f64; #nr]; LANES] #block_param) {
            // SAFETY: as the caller guarantees.
            unsafe { #inner(x, p, res #block_arg) }
        }
        /// # Safety
        /// The CPU must have AVX.
        #[cfg(target_arch = "x86_64")]
        #[inline(always)]
        unsafe fn #inner(x: [&[f64; #ni]; LANES], p: [&[f64]; LANES], res: &mut [[f64; #nr]; LANES] #block_param) {
            // The lane versions of the operators, methods and guarded
            // primitives the expressions below use (shadowing `support`).
            #[allow(unused_imports)]
            use super::super::lanes::{F64x4, add_pair, params, store_pair, sgn, step, guard_div, atan_ratio, atan_ratio_ds};
            let mut res = res.each_mut();
            #block_bind
            // SAFETY: the CPU has AVX (the caller's guarantee), which every
            // `F64x4` value and lane function below needs.
            unsafe { #body }
        }
    }
}

/// The module for one kernel.
pub fn kernel_module(k: &Kernel) -> TokenStream {
    let g = &k.graph;
    let name_str = k.name;
    let modname = ident(k.name);
    let (ni, nr, nb) = shape(k.family);
    let np = Literal::usize_unsuffixed(k.params.len());
    let nnz_n = k.jacobian.len();
    let nnz = Literal::usize_unsuffixed(nnz_n);
    let params: Vec<&str> = k.params.iter().map(|p| p.name).collect();
    let doc = k.doc;
    // Import the guarded primitives only where the kernel calls one.
    let uses_support = (0..g.len()).any(|i| {
        matches!(
            g.node(Id(i as u32)),
            Node::Sign(_)
                | Node::Step(_)
                | Node::AtanRatio(..)
                | Node::AtanRatioDs(..)
                | Node::GuardDiv(..)
        )
    });
    let support = if uses_support {
        quote!(
            use super::super::support::*;
        )
    } else {
        quote!()
    };
    let active: Vec<(usize, Id)> = k.active_rows().collect();
    let res_roots: Vec<Id> = active.iter().map(|&(_, id)| id).collect();
    let mut all_roots = res_roots.clone();
    all_roots.extend(k.jacobian.iter().map(|e| e.value));

    let (pre_eval, names_eval, p_eval) = prelude(k, &all_roots, false);
    let (pre_res, names_res, p_res) = prelude(k, &res_roots, false);
    let p_slice = |used: bool| {
        if used {
            quote!(let p = &p[..#np];)
        } else {
            quote!(let _ = p;)
        }
    };
    let (ps_eval, ps_res) = (p_slice(p_eval), p_slice(p_res));
    let jac_stmts: Vec<TokenStream> = k
        .jacobian
        .iter()
        .enumerate()
        .map(|(j, e)| {
            let v = tokens(g, e.value, &names_eval).0;
            let j = Literal::usize_unsuffixed(j);
            quote!(jac[#j] = #v;)
        })
        .collect();
    // The same entries added into the dense 14 x 28 row-major block at
    // constant positions, so the assembly needs no scatter map
    // (`rodcore::kernel::ElementBlockFn`). Each entry's tokens are built once:
    // the largest kernels have thousands.
    let block_entries: Vec<(Literal, TokenStream)> = k
        .jacobian
        .iter()
        .map(|e| {
            let v = tokens(g, e.value, &names_eval).0;
            let pos = Literal::usize_unsuffixed(
                usize::from(e.row) * k.family.inputs() + usize::from(e.col),
            );
            (pos, v)
        })
        .collect();
    let block_stmts: Vec<TokenStream> = block_entries
        .iter()
        .map(|(pos, v)| quote!(block[#pos] += #v;))
        .collect();
    // The first term of an element lands on a zero block: it may set its
    // entries instead of adding them (no load and add of a zero per entry).
    // Only the kernels that get a `set_block` need these.
    let set_stmts: Vec<TokenStream> = if k.copies.set_block {
        block_entries
            .iter()
            .map(|(pos, v)| quote!(block[#pos] = #v;))
            .collect()
    } else {
        Vec::new()
    };
    let jac_slice = if nnz_n > 0 {
        quote!(let jac = &mut jac[..#nnz];)
    } else {
        quote!(let _ = jac;)
    };

    match k.family {
        Family::Element => {
            let res_stmts = |names: &Names| -> Vec<TokenStream> {
                active
                    .iter()
                    .map(|&(row, id)| {
                        let v = tokens(g, id, names).0;
                        let row = Literal::usize_unsuffixed(row);
                        quote!(res[#row] += #v;)
                    })
                    .collect()
            };
            let (re, rr) = (res_stmts(&names_eval), res_stmts(&names_res));
            let res_unused = if active.is_empty() {
                quote!(let _ = (x, res);)
            } else {
                quote!()
            };
            let body = quote! {
                #ps_eval
                #res_unused
                #pre_eval
                #(#re)*
            };
            let add_block = block_fn(
                "add_block",
                doc_lines(&[
                    " Adds the residual contribution to `res`, and each Jacobian entry",
                    " at its position to the dense 14 x 28 row-major block. Runs the",
                    " AVX-512 copy where `simd` proves the CPU has it (see `add_block_body`).",
                ]),
                doc_lines(&[
                    " `add_block_body` compiled with AVX-512: 32 registers instead of",
                    " 16, so fewer spills (about 20 % faster for the bare rod). The",
                    " same IEEE operations in the same order (no fused multiply-add is",
                    " formed), so the same bits. The residual alone spills little and",
                    " gains nothing, so it has no such copy.",
                ]),
                &body,
                &block_stmts,
            );
            let set_block = if k.copies.set_block {
                block_fn(
                    "set_block",
                    doc_lines(&[
                        " As `add_block`, but each Jacobian entry is stored at its",
                        " position instead of added (the residual is still added):",
                        " for the first term of an element, whose block is zero. The",
                        " same values as `add_block` on a zero block (an entry of",
                        " -0.0 stays -0.0, where adding it to 0.0 gives 0.0).",
                    ]),
                    doc_lines(&[]),
                    &body,
                    &set_stmts,
                )
            } else {
                quote!()
            };
            let lanes = if k.copies.lanes {
                lane_functions(k, &active, &all_roots, &res_roots)
            } else {
                quote!()
            };
            let pattern = k.jacobian.iter().map(|e| {
                let (r, c) = (Literal::u8_unsuffixed(e.row), Literal::u8_unsuffixed(e.col));
                quote!((#r, #c))
            });
            quote! {
                #[doc = #doc]
                #[allow(non_snake_case, unused_variables, clippy::all)]
                pub mod #modname {
                    #support
                    pub const NAME: &str = #name_str;
                    pub const PARAMS: [&str; #np] = [#(#params),*];
                    pub const NNZ: usize = #nnz;
                    /// Structural nonzeros `(row, column)`, row-major.
                    pub const PATTERN: [(u8, u8); #nnz] = [#(#pattern),*];
                    /// Adds the residual contribution to `res`, writes the Jacobian entries
                    /// in the order of `PATTERN`: `add_block` at this CPU's level on a zero
                    /// block, gathered (one body, so what is checked is what the assembly
                    /// runs).
                    pub fn eval(x: &[f64; #ni], p: &[f64], res: &mut [f64; #nr], jac: &mut [f64]) {
                        let mut block = [0.0; #nb];
                        add_block(rodcore::kernel::Simd::detect(), x, p, res, &mut block);
                        for (j, &(r, c)) in jac[..NNZ].iter_mut().zip(PATTERN.iter()) {
                            *j = block[usize::from(r) * #ni + usize::from(c)];
                        }
                    }
                    #add_block
                    #set_block
                    #lanes
                    /// Adds the residual contribution to `res`.
                    pub fn residual(x: &[f64; #ni], p: &[f64], res: &mut [f64; #nr]) {
                        #ps_res
                        #res_unused
                        #pre_res
                        #(#rr)*
                    }
                }
            }
        }
        Family::End => {
            let value = |names: &Names| match active.first() {
                Some(&(_, id)) => tokens(g, id, names).0,
                None => quote!(0.0),
            };
            let (ve, vr) = (value(&names_eval), value(&names_res));
            let pattern = k.jacobian.iter().map(|e| Literal::u8_unsuffixed(e.col));
            quote! {
                #[doc = #doc]
                #[allow(non_snake_case, unused_variables, clippy::all)]
                pub mod #modname {
                    #support
                    pub const NAME: &str = #name_str;
                    pub const PARAMS: [&str; #np] = [#(#params),*];
                    pub const NNZ: usize = #nnz;
                    /// Structural nonzeros: columns (14 node unknowns, then `tau`).
                    pub const PATTERN: [u8; #nnz] = [#(#pattern),*];
                    /// Returns the row's value and writes its Jacobian entries.
                    pub fn eval(x: &[f64; #ni], p: &[f64], jac: &mut [f64]) -> f64 {
                        #ps_eval
                        #jac_slice
                        #pre_eval
                        #(#jac_stmts)*
                        #ve
                    }
                    /// Returns the row's value.
                    pub fn residual(x: &[f64; #ni], p: &[f64]) -> f64 {
                        #ps_res
                        #pre_res
                        #vr
                    }
                }
            }
        }
    }
}

/// The lane copies of a kernel (`set_block_lanes` or `add_block_lanes`, and
/// `residual_lanes`): the scalar functions' expressions over `F64x4`, the
/// residual added and the block entries stored or added in pairs of
/// positions.
fn lane_functions(
    k: &Kernel,
    active: &[(usize, Id)],
    all_roots: &[Id],
    res_roots: &[Id],
) -> TokenStream {
    let g = &k.graph;
    let np = Literal::usize_unsuffixed(k.params.len());
    let functions = |roots: &[Id], mode: LaneMode| {
        let (pre, names, uses_params) = prelude(k, roots, true);
        let p_bind = if uses_params {
            quote!(let p = params::<#np>(p);)
        } else {
            quote!(let _ = p;)
        };
        let value = |id: Option<Id>, gap: TokenStream| match id {
            Some(id) => tokens(g, id, &names).0,
            None => gap,
        };
        // Rows and block positions in pairs (`add_pair`, `store_pair` into
        // `dst`, `gap` where a pair has one value only): a pair never
        // straddles two rows of the block (28 columns).
        let pair_stmts = |entries: Vec<(usize, Id)>, func: &str, dst: &str, gap: TokenStream| {
            let (func, dst) = (ident(func), ident(dst));
            pairs(entries.into_iter())
                .map(|(i, a, b)| {
                    let (a, b) = (value(a, gap.clone()), value(b, gap.clone()));
                    let i = Literal::usize_unsuffixed(i);
                    quote!(#func(&mut #dst, #i, #a, #b);)
                })
                .collect::<Vec<TokenStream>>()
        };
        let res_stmts = pair_stmts(active.to_vec(), "add_pair", "res", quote!(-0.0));
        let entries: Vec<(usize, Id)> = k
            .jacobian
            .iter()
            .map(|e| {
                (
                    usize::from(e.row) * k.family.inputs() + usize::from(e.col),
                    e.value,
                )
            })
            .collect();
        let block_stmts = match mode {
            LaneMode::Set => pair_stmts(entries, "store_pair", "block", quote!(0.0)),
            LaneMode::Add => pair_stmts(entries, "add_pair", "block", quote!(-0.0)),
            LaneMode::Residual => Vec::new(),
        };
        quote! {
            #p_bind
            #pre
            #(#res_stmts)*
            #(#block_stmts)*
        }
    };
    let block = if k.copies.set_block {
        lanes_fn(
            "set_block_lanes",
            "set_block",
            doc_lines(&[
                " `set_block` for four elements at once, element `l` in lane `l`",
                " (`x[l]`, `p[l]`, `res[l]`, `block[l]`): in each lane the bits",
                " `set_block` computes on that lane's inputs, on a block that is",
                " zero off the pattern (where `+0.0` may be stored).",
            ]),
            &functions(all_roots, LaneMode::Set),
            LaneMode::Set,
        )
    } else {
        lanes_fn(
            "add_block_lanes",
            "add_block",
            doc_lines(&[
                " `add_block` for four elements at once, element `l` in lane `l`",
                " (`x[l]`, `p[l]`, `res[l]`, `block[l]`): in each lane the bits",
                " `add_block` computes on that lane's inputs.",
            ]),
            &functions(all_roots, LaneMode::Add),
            LaneMode::Add,
        )
    };
    let residual = lanes_fn(
        "residual_lanes",
        "residual",
        doc_lines(&[
            " `residual` for four elements at once, element `l` in lane `l`:",
            " in each lane the bits `residual` computes on that lane's inputs.",
        ]),
        &functions(res_roots, LaneMode::Residual),
        LaneMode::Residual,
    );
    quote! {
        /// Elements a lane copy evaluates at once (`rodcore::kernel::LANES`).
        pub const LANES: usize = 4;
        #block
        #residual
    }
}

/// `(index, value)` pairs, ascending by index, grouped two by two as
/// `(even index, value there, value at the next index)`.
fn pairs(
    entries: impl Iterator<Item = (usize, Id)>,
) -> impl Iterator<Item = (usize, Option<Id>, Option<Id>)> {
    let mut out: Vec<(usize, Option<Id>, Option<Id>)> = Vec::new();
    for (i, id) in entries {
        let even = i - i % 2;
        if out.last().map(|p| p.0) != Some(even) {
            out.push((even, None, None));
        }
        let Some(last) = out.last_mut() else { continue };
        if i % 2 == 0 {
            last.1 = Some(id);
        } else {
            last.2 = Some(id);
        }
    }
    out.into_iter()
}

#[cfg(test)]
mod tests {
    use super::kernel_module;
    use crate::kernel::{Family, Kernel};

    /// The name the emitted module gives the temporary `r1 * r2`.
    fn name_of_product(k: &Kernel) -> String {
        let code = kernel_module(k).to_string();
        let at = code
            .find("= r1 * r2 ;")
            .unwrap_or_else(|| panic!("no temporary r1 * r2 in {code}"));
        let before = code[..at].trim_end();
        before[before.rfind(' ').map_or(0, |i| i + 1)..].to_string()
    }

    #[test]
    fn a_temporary_keeps_its_name_when_the_model_adds_one_before_it() {
        // `s = r1 r2` is a temporary (used twice) in both kernels; the second
        // builds another temporary, `u = r3 r4`, before it.
        let alone = Kernel::new("alone", Family::End, "", &[], |x, _| {
            let s = x[0] * x[1];
            vec![s * s]
        });
        let after = Kernel::new("after", Family::End, "", &[], |x, _| {
            let u = x[2] * x[3];
            let s = x[0] * x[1];
            vec![u * u + s * s]
        });
        assert_eq!(name_of_product(&alone), name_of_product(&after));
    }
}
