//! The numeric kernels of the sea and the gusts: rotating phasors and sums
//! over wave components and gust harmonics. Each sum runs in [`LANES`]
//! interleaved partial sums (element k into lane k mod LANES, the lanes added
//! pairwise at the end): independent additions a processor overlaps and
//! vectorizes, where one running sum waits on each addition. The order is
//! fixed, so the numbers are the same on every machine.
//!
//! Each kernel is written twice: portably (plain Rust, the x86-64 baseline
//! the FMUs are built for) and with AVX intrinsics, used on processors that
//! have AVX (detected at run time). The AVX code does the same operations in
//! the same order, lane by lane, with no fused multiply-add, so both give
//! the same numbers to the bit (tested below).

/// The partial sums of every sum here.
pub(super) const LANES: usize = 4;

/// The lanes' partial sums added: (l0 + l1) + (l2 + l3).
#[inline(always)]
fn total(l: [f64; LANES]) -> f64 {
    (l[0] + l[1]) + (l[2] + l[3])
}

#[cfg(target_arch = "x86_64")]
fn have_avx() -> bool {
    std::arch::is_x86_feature_detected!("avx")
}

/// (re + i·im) ← (re + i·im)·(rr + i·ri), elementwise.
pub(super) fn rotate(re: &mut [f64], im: &mut [f64], rr: &[f64], ri: &[f64]) {
    let n = re.len().min(im.len()).min(rr.len()).min(ri.len());
    let (re, im, rr, ri) = (&mut re[..n], &mut im[..n], &rr[..n], &ri[..n]);
    #[cfg(target_arch = "x86_64")]
    if have_avx() {
        // SAFETY: the processor has AVX; the four slices have n elements.
        return unsafe { avx::rotate(re, im, rr, ri) };
    }
    portable::rotate(re, im, rr, ri);
}

/// [`rotate`], then Σ aₖ·reₖ by lanes over the rotated real parts (as
/// [`dot`] would give it), in one pass.
pub(super) fn rotate_dot(re: &mut [f64], im: &mut [f64], rr: &[f64], ri: &[f64], a: &[f64]) -> f64 {
    let n = re
        .len()
        .min(im.len())
        .min(rr.len())
        .min(ri.len())
        .min(a.len());
    let (re, im, rr, ri, a) = (&mut re[..n], &mut im[..n], &rr[..n], &ri[..n], &a[..n]);
    #[cfg(target_arch = "x86_64")]
    if have_avx() {
        // SAFETY: as in `rotate`.
        return unsafe { avx::rotate_dot(re, im, rr, ri, a) };
    }
    portable::rotate(re, im, rr, ri);
    portable::dot(a, re)
}

/// Σ xₖ·yₖ by lanes.
pub(super) fn dot(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len().min(y.len());
    let (x, y) = (&x[..n], &y[..n]);
    #[cfg(target_arch = "x86_64")]
    if have_avx() {
        // SAFETY: as in `rotate`.
        return unsafe { avx::dot(x, y) };
    }
    portable::dot(x, y)
}

/// Tables `a`, `b` and phasor parts `y0`, `y1` cut to their common length
/// (the kernels index them all up to it).
#[allow(clippy::type_complexity)]
fn common_length<'s, const T: usize>(
    a: [&'s [f64]; T],
    b: [&'s [f64]; T],
    y0: &'s [f64],
    y1: &'s [f64],
) -> ([&'s [f64]; T], [&'s [f64]; T], &'s [f64], &'s [f64]) {
    let n = a
        .iter()
        .chain(&b)
        .map(|v| v.len())
        .fold(y0.len().min(y1.len()), usize::min);
    (a.map(|v| &v[..n]), b.map(|v| &v[..n]), &y0[..n], &y1[..n])
}

/// Σ (aᵠₖ + f·bᵠₖ)·yₖ by lanes for three tables q = 0, 1, 2 and two y at
/// once: tables interpolated at fraction f between two directions (each
/// computed once per element), summed against both parts of the phasors,
/// each y read once.
pub(super) fn dot_interp2x3(
    a: [&[f64]; 3],
    b: [&[f64]; 3],
    f: f64,
    y0: &[f64],
    y1: &[f64],
) -> [[f64; 2]; 3] {
    let (a, b, y0, y1) = common_length(a, b, y0, y1);
    #[cfg(target_arch = "x86_64")]
    if have_avx() {
        // SAFETY: as in `rotate`.
        return unsafe { avx::dot_interp2x3(a, b, f, y0, y1) };
    }
    std::array::from_fn(|q| portable::dot_interp2(a[q], b[q], f, y0, y1))
}

/// Σ (aᵗₖ + f·bᵗₖ)·y_{t mod 2, k} by lanes for T tables: the even tables
/// against y0, the odd ones against y1 (the real and imaginary parts of the
/// wave motions' a·H against the phasors' cosines and sines), each
/// interpolated at fraction f between two directions, in one pass.
pub(super) fn dot_interp_alternating<const T: usize>(
    a: [&[f64]; T],
    b: [&[f64]; T],
    f: f64,
    y0: &[f64],
    y1: &[f64],
) -> [f64; T] {
    let (a, b, y0, y1) = common_length(a, b, y0, y1);
    #[cfg(target_arch = "x86_64")]
    if have_avx() {
        // SAFETY: as in `rotate`.
        return unsafe { avx::dot_interp_alternating(a, b, f, y0, y1) };
    }
    portable::dot_interp_alternating(a, b, f, y0, y1)
}

/// The kernels in plain Rust; the slices have equal lengths.
mod portable {
    use super::{total, LANES};

    pub(super) fn rotate(re: &mut [f64], im: &mut [f64], rr: &[f64], ri: &[f64]) {
        for k in 0..re.len() {
            let (c, s) = (re[k], im[k]);
            re[k] = c * rr[k] - s * ri[k];
            im[k] = c * ri[k] + s * rr[k];
        }
    }

    pub(super) fn dot(x: &[f64], y: &[f64]) -> f64 {
        let mut acc = [0.0f64; LANES];
        for k in 0..x.len() {
            acc[k % LANES] += x[k] * y[k];
        }
        total(acc)
    }

    pub(super) fn dot_interp_alternating<const T: usize>(
        a: [&[f64]; T],
        b: [&[f64]; T],
        f: f64,
        y0: &[f64],
        y1: &[f64],
    ) -> [f64; T] {
        let mut acc = [[0.0f64; LANES]; T];
        for k in 0..y0.len() {
            for (t, s) in acc.iter_mut().enumerate() {
                let y = if t % 2 == 0 { y0[k] } else { y1[k] };
                s[k % LANES] += (a[t][k] + f * b[t][k]) * y;
            }
        }
        acc.map(total)
    }

    pub(super) fn dot_interp2(a: &[f64], b: &[f64], f: f64, y0: &[f64], y1: &[f64]) -> [f64; 2] {
        let mut acc = [[0.0f64; LANES]; 2];
        for k in 0..a.len() {
            let amp = a[k] + f * b[k];
            acc[0][k % LANES] += amp * y0[k];
            acc[1][k % LANES] += amp * y1[k];
        }
        acc.map(total)
    }
}

/// The kernels with AVX: four lanes in one 256-bit register, the same
/// operations per lane as `portable`; the tail (fewer than four elements)
/// goes into the lanes it belongs to in plain Rust. The slices have equal
/// lengths.
#[cfg(target_arch = "x86_64")]
mod avx {
    use super::{total, LANES};
    use std::arch::x86_64::*;

    #[target_feature(enable = "avx")]
    unsafe fn lanes(v: __m256d) -> [f64; LANES] {
        let mut a = [0.0f64; LANES];
        _mm256_storeu_pd(a.as_mut_ptr(), v);
        a
    }

    /// Rotate the four phasors at k (k + 4 ≤ the slices' length); returns
    /// their new real parts.
    #[target_feature(enable = "avx")]
    #[inline]
    unsafe fn rotate4(re: &mut [f64], im: &mut [f64], rr: &[f64], ri: &[f64], k: usize) -> __m256d {
        let c = _mm256_loadu_pd(re.as_ptr().add(k));
        let s = _mm256_loadu_pd(im.as_ptr().add(k));
        let r = _mm256_loadu_pd(rr.as_ptr().add(k));
        let q = _mm256_loadu_pd(ri.as_ptr().add(k));
        let nr = _mm256_sub_pd(_mm256_mul_pd(c, r), _mm256_mul_pd(s, q));
        let ni = _mm256_add_pd(_mm256_mul_pd(c, q), _mm256_mul_pd(s, r));
        _mm256_storeu_pd(re.as_mut_ptr().add(k), nr);
        _mm256_storeu_pd(im.as_mut_ptr().add(k), ni);
        nr
    }

    #[target_feature(enable = "avx")]
    pub(super) unsafe fn rotate(re: &mut [f64], im: &mut [f64], rr: &[f64], ri: &[f64]) {
        let full = re.len() / LANES * LANES;
        let mut k = 0;
        while k < full {
            rotate4(re, im, rr, ri, k);
            k += LANES;
        }
        super::portable::rotate(&mut re[full..], &mut im[full..], &rr[full..], &ri[full..]);
    }

    #[target_feature(enable = "avx")]
    pub(super) unsafe fn rotate_dot(
        re: &mut [f64],
        im: &mut [f64],
        rr: &[f64],
        ri: &[f64],
        a: &[f64],
    ) -> f64 {
        let n = re.len();
        let full = n / LANES * LANES;
        let mut acc = _mm256_setzero_pd();
        let mut k = 0;
        while k < full {
            let nr = rotate4(re, im, rr, ri, k);
            acc = _mm256_add_pd(acc, _mm256_mul_pd(_mm256_loadu_pd(a.as_ptr().add(k)), nr));
            k += LANES;
        }
        super::portable::rotate(&mut re[full..], &mut im[full..], &rr[full..], &ri[full..]);
        let mut l = lanes(acc);
        for k in full..n {
            l[k - full] += a[k] * re[k];
        }
        total(l)
    }

    #[target_feature(enable = "avx")]
    pub(super) unsafe fn dot(x: &[f64], y: &[f64]) -> f64 {
        let n = x.len();
        let full = n / LANES * LANES;
        let mut acc = _mm256_setzero_pd();
        let mut k = 0;
        while k < full {
            let p = _mm256_mul_pd(
                _mm256_loadu_pd(x.as_ptr().add(k)),
                _mm256_loadu_pd(y.as_ptr().add(k)),
            );
            acc = _mm256_add_pd(acc, p);
            k += LANES;
        }
        let mut a = lanes(acc);
        for k in full..n {
            a[k - full] += x[k] * y[k];
        }
        total(a)
    }

    #[target_feature(enable = "avx")]
    pub(super) unsafe fn dot_interp_alternating<const T: usize>(
        a: [&[f64]; T],
        b: [&[f64]; T],
        f: f64,
        y0: &[f64],
        y1: &[f64],
    ) -> [f64; T] {
        let n = y0.len();
        let full = n / LANES * LANES;
        let fv = _mm256_set1_pd(f);
        let mut s = [_mm256_setzero_pd(); T];
        let mut k = 0;
        while k < full {
            let y = [
                _mm256_loadu_pd(y0.as_ptr().add(k)),
                _mm256_loadu_pd(y1.as_ptr().add(k)),
            ];
            for t in 0..T {
                let amp = _mm256_add_pd(
                    _mm256_loadu_pd(a[t].as_ptr().add(k)),
                    _mm256_mul_pd(fv, _mm256_loadu_pd(b[t].as_ptr().add(k))),
                );
                s[t] = _mm256_add_pd(s[t], _mm256_mul_pd(amp, y[t % 2]));
            }
            k += LANES;
        }
        let mut out = [0.0; T];
        for t in 0..T {
            let mut l = lanes(s[t]);
            let y = if t % 2 == 0 { y0 } else { y1 };
            for k in full..n {
                l[k - full] += (a[t][k] + f * b[t][k]) * y[k];
            }
            out[t] = total(l);
        }
        out
    }

    #[target_feature(enable = "avx")]
    pub(super) unsafe fn dot_interp2x3(
        a: [&[f64]; 3],
        b: [&[f64]; 3],
        f: f64,
        y0: &[f64],
        y1: &[f64],
    ) -> [[f64; 2]; 3] {
        let n = y0.len();
        let full = n / LANES * LANES;
        let fv = _mm256_set1_pd(f);
        let mut s = [[_mm256_setzero_pd(); 2]; 3];
        let mut k = 0;
        while k < full {
            let c = _mm256_loadu_pd(y0.as_ptr().add(k));
            let d = _mm256_loadu_pd(y1.as_ptr().add(k));
            for q in 0..3 {
                let amp = _mm256_add_pd(
                    _mm256_loadu_pd(a[q].as_ptr().add(k)),
                    _mm256_mul_pd(fv, _mm256_loadu_pd(b[q].as_ptr().add(k))),
                );
                s[q][0] = _mm256_add_pd(s[q][0], _mm256_mul_pd(amp, c));
                s[q][1] = _mm256_add_pd(s[q][1], _mm256_mul_pd(amp, d));
            }
            k += LANES;
        }
        let mut out = [[0.0; 2]; 3];
        for q in 0..3 {
            let (mut l0, mut l1) = (lanes(s[q][0]), lanes(s[q][1]));
            for k in full..n {
                let amp = a[q][k] + f * b[q][k];
                l0[k - full] += amp * y0[k];
                l1[k - full] += amp * y1[k];
            }
            out[q] = [total(l0), total(l1)];
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Awkward numbers of every size from 0 to 41 (tails of 0–3 elements),
    /// spanning magnitudes, so that any difference in the order of
    /// operations shows in the last bits.
    fn data(n: usize, seed: u64) -> Vec<f64> {
        let mut x = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
        (0..n)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                let u = (x >> 11) as f64 / (1u64 << 53) as f64;
                (u - 0.5) * 10f64.powi((x % 9) as i32 - 4)
            })
            .collect()
    }

    /// The AVX kernels give the portable kernels' numbers bit for bit (on a
    /// processor without AVX both paths are the portable one).
    #[test]
    fn the_avx_kernels_equal_the_portable_ones_bit_for_bit() {
        #[cfg(target_arch = "x86_64")]
        if have_avx() {
            for n in 0..42 {
                let (a, b, y0, y1) = (data(n, 1), data(n, 2), data(n, 3), data(n, 4));
                let f = 0.37;
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                unsafe {
                    assert_eq!(
                        avx::dot(&a, &y0).to_bits(),
                        portable::dot(&a, &y0).to_bits()
                    );
                    let (a2, b2, a3, b3) = (data(n, 5), data(n, 6), data(n, 7), data(n, 8));
                    let (ts, us) = ([&a[..], &a2, &a3], [&b[..], &b2, &b3]);
                    assert_eq!(
                        avx::dot_interp_alternating(ts, us, f, &y0, &y1).map(f64::to_bits),
                        portable::dot_interp_alternating(ts, us, f, &y0, &y1).map(f64::to_bits),
                        "n = {n}"
                    );
                    // Table by table: the even ones against y0, the odd ones against y1.
                    let single = |t: usize, y: &[f64]| {
                        portable::dot_interp_alternating([ts[t]], [us[t]], f, y, y)[0]
                    };
                    assert_eq!(
                        portable::dot_interp_alternating(ts, us, f, &y0, &y1).map(f64::to_bits),
                        [single(0, &y0), single(1, &y1), single(2, &y0)].map(f64::to_bits),
                        "n = {n}"
                    );
                    let three = avx::dot_interp2x3([&a, &a2, &a3], [&b, &b2, &b3], f, &y0, &y1);
                    let one_by_one = [
                        portable::dot_interp2(&a, &b, f, &y0, &y1),
                        portable::dot_interp2(&a2, &b2, f, &y0, &y1),
                        portable::dot_interp2(&a3, &b3, f, &y0, &y1),
                    ];
                    assert_eq!(
                        three.map(|x| x.map(f64::to_bits)),
                        one_by_one.map(|x| x.map(f64::to_bits)),
                        "n = {n}"
                    );
                    let (mut r3, mut i3) = (a.clone(), b.clone());
                    let fused = avx::rotate_dot(&mut r3, &mut i3, &y0, &y1, &a2);
                    let (mut r4, mut i4) = (a.clone(), b.clone());
                    portable::rotate(&mut r4, &mut i4, &y0, &y1);
                    assert_eq!(
                        fused.to_bits(),
                        portable::dot(&a2, &r4).to_bits(),
                        "n = {n}"
                    );
                    assert_eq!((bits(&r3), bits(&i3)), (bits(&r4), bits(&i4)), "n = {n}");
                    let (mut r1, mut i1) = (a.clone(), b.clone());
                    let (mut r2, mut i2) = (a.clone(), b.clone());
                    avx::rotate(&mut r1, &mut i1, &y0, &y1);
                    portable::rotate(&mut r2, &mut i2, &y0, &y1);
                    assert_eq!((bits(&r1), bits(&i1)), (bits(&r2), bits(&i2)), "n = {n}");
                }
            }
        }
    }

    /// The lanes are what the documentation says: element k in lane k mod 4,
    /// the lanes added as (l0 + l1) + (l2 + l3). With values whose sum
    /// depends on the order (1e16 and 1), a running sum would give another
    /// result.
    #[test]
    fn sums_run_in_four_interleaved_lanes() {
        let x = [1e16, 1.0, 1.0, 1.0, -1e16, 1.0, 1.0, 1.0, 1.0];
        let ones = [1.0; 9];
        // Lanes: l0 = 1e16 - 1e16 + 1 = 1, l1 = 2, l2 = 2, l3 = 2: 7.
        assert_eq!(dot(&x, &ones), 7.0);
        let running: f64 = x.iter().sum();
        assert_ne!(running, 7.0, "a running sum loses the ones next to 1e16");
        assert_eq!(
            dot_interp_alternating([&x, &ones], [&ones; 2], 0.0, &ones, &x),
            [7.0; 2]
        );
        let three = dot_interp2x3([&x; 3], [&ones; 3], 0.0, &ones, &x);
        assert_eq!(three, [[7.0, dot(&x, &x)]; 3]);
    }
}
