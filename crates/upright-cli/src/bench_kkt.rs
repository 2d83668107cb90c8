//! `upright bench kkt DIR`: factorises the KKT matrices `upright predict --kkt-dump` wrote,
//! with each candidate linear solver and ordering, so the choice is made from numbers
//! (issue 19): feral as ripopt configures it (its default ordering, then AMD, AMF and
//! METIS nested dissection), and faer's supernodal Bunch-Kaufman LDLᵀ (pivoting inside
//! supernodes only, forced supernodal; a non-finite factor is reported as a failure) with
//! AMD and with the natural time-stage order, in which every constraint row follows the
//! last variable it touches (a problem with parameters or a free time, whose columns come
//! after the grid's, puts the rows touching them last). Factor entries are each library's
//! own count: feral's the lower triangle, faer's whole supernode blocks, so they are not
//! comparable between the two. Every candidate runs serially
//! (feral's serial multifrontal driver, faer without parallelism).

use crate::bench_args::BenchArgs;
use faer::dyn_stack::{GlobalPodBuffer, PodStack};
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, BunchKaufmanRegularization, CholeskySymbolicParams,
    SymmetricOrdering,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Parallelism, Side};
use feral::numeric::factorize::{
    factorize_multifrontal_with_workspace, FactorWorkspace, NumericParams,
};
use feral::scaling::ScalingStrategy;
use feral::symbolic::supernode::SupernodeParams;
use feral::symbolic::{symbolic_factorize, symbolic_factorize_with_method, OrderingMethod};
use feral::{CscMatrix, ZeroPivotAction};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// A lower-triangle matrix read from a Matrix Market file.
struct Lower {
    n: usize,
    rows: Vec<usize>,
    cols: Vec<usize>,
    vals: Vec<f64>,
}

/// Reads a real symmetric coordinate Matrix Market file (lower triangle, one-based).
fn read_mtx(path: &Path) -> Result<Lower, String> {
    let file = path.display();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{file}: cannot read: {e}"))?;
    let banner = text.lines().next().unwrap_or("");
    if !banner
        .to_ascii_lowercase()
        .starts_with("%%matrixmarket matrix coordinate real symmetric")
    {
        return Err(format!(
            "{file}: first line `{banner}`: expected `%%MatrixMarket matrix coordinate real symmetric`"
        ));
    }
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.starts_with('%'));
    let (_, size) = lines.next().ok_or(format!("{file}: no size line"))?;
    let dims: Vec<usize> = size
        .split_whitespace()
        .map(|t| {
            t.parse()
                .map_err(|_| format!("{file}: size line `{size}`: not three counts"))
        })
        .collect::<Result<_, _>>()?;
    let [n, n2, nnz] = dims[..] else {
        return Err(format!(
            "{file}: size line `{size}`: expected `rows columns entries`"
        ));
    };
    if n != n2 {
        return Err(format!("{file}: a {n} x {n2} matrix is not square"));
    }
    let mut m = Lower {
        n,
        rows: Vec::with_capacity(nnz),
        cols: Vec::with_capacity(nnz),
        vals: Vec::with_capacity(nnz),
    };
    for (k, l) in lines {
        let bad = || {
            format!(
                "{file}:{}: `{l}`: expected `row column value` inside 1..={n}",
                k + 1
            )
        };
        let f: Vec<&str> = l.split_whitespace().collect();
        let [r, c, v] = f[..] else { return Err(bad()) };
        let (r, c): (usize, usize) = (r.parse().map_err(|_| bad())?, c.parse().map_err(|_| bad())?);
        let v: f64 = v.parse().map_err(|_| bad())?;
        if r == 0 || c == 0 || r > n || c > n || !v.is_finite() {
            return Err(bad());
        }
        let (r, c) = if r >= c { (r, c) } else { (c, r) };
        m.rows.push(r - 1);
        m.cols.push(c - 1);
        m.vals.push(v);
    }
    if m.vals.len() != nnz {
        return Err(format!(
            "{file}: {} entries, the size line says {nnz}",
            m.vals.len()
        ));
    }
    Ok(m)
}

/// The natural time-stage order of a KKT matrix whose first `variables` rows are the
/// NLP's variables in grid order (then slacks, then constraints): every other row placed
/// after the last variable it touches; a permutation `order[new] = old`.
fn stage_order(m: &Lower, variables: usize) -> Vec<usize> {
    let mut last = vec![0usize; m.n];
    for (&r, &c) in m.rows.iter().zip(&m.cols) {
        if r >= variables && c < variables {
            last[r] = last[r].max(c);
        }
    }
    // Slacks sit with their constraint row: a slack's position is that of its row.
    for (&r, &c) in m.rows.iter().zip(&m.cols) {
        if r >= variables && c >= variables && r != c {
            last[c] = last[c].max(last[r]);
        }
    }
    let mut key: Vec<(usize, usize, usize)> = (0..m.n)
        .map(|i| match i < variables {
            true => (i, 0, i),
            false => (last[i], 1, i),
        })
        .collect();
    key.sort_unstable();
    key.into_iter().map(|(_, _, i)| i).collect()
}

/// One candidate's figures on one matrix.
struct Measured {
    analysis_ms: f64,
    factor_ms: f64,
    factor_nnz: usize,
    inertia: String,
}

/// feral with ripopt's numeric settings (`FeralLdl::new` in ripopt 0.8.2: zero pivots
/// accepted, no scaling, zero tolerances 1e-10 and 1e-20), on one thread.
fn feral(m: &Lower, method: Option<OrderingMethod>, repeats: u32) -> Result<Measured, String> {
    let csc =
        CscMatrix::from_triplets(m.n, &m.rows, &m.cols, &m.vals).map_err(|e| e.to_string())?;
    let mut params = NumericParams::default();
    params.bk.on_zero_pivot = ZeroPivotAction::ForceAccept;
    params.scaling = ScalingStrategy::Identity;
    params.bk.zero_tol = 1e-10;
    params.bk.zero_tol_2x2 = 1e-20;
    let snode = SupernodeParams::default();
    let t = Instant::now();
    let symbolic = match method {
        None => symbolic_factorize(&csc, &snode),
        Some(k) => symbolic_factorize_with_method(&csc, &snode, k),
    }
    .map_err(|e| e.to_string())?;
    let analysis_ms = t.elapsed().as_secs_f64() * 1e3;
    let mut ws = FactorWorkspace::new();
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..repeats {
        let t = Instant::now();
        let r = factorize_multifrontal_with_workspace(&csc, &symbolic, &params, &mut ws)
            .map_err(|e| e.to_string())?;
        times.push(t.elapsed().as_secs_f64() * 1e3);
        last = Some(r);
    }
    let (factors, inertia) = last.ok_or("no repeat")?;
    let b = multiply(m, &vec![1.0; m.n]);
    let x = feral::numeric::solve::solve_sparse(&factors, &b).map_err(|e| e.to_string())?;
    Ok(Measured {
        analysis_ms,
        factor_ms: median(&mut times),
        factor_nnz: factors.factor_nnz(),
        inertia: format!(
            "{}+ {}- {}0 (backward error {:.1e})",
            inertia.positive,
            inertia.negative,
            inertia.zero,
            backward_error(m, &x, &b)
        ),
    })
}

/// faer's supernodal Bunch-Kaufman LDLᵀ (pivots within supernodes, no delayed pivots)
/// with `order` (`None`: faer's AMD), on one thread. faer returns no inertia.
fn faer_bk(m: &Lower, order: Option<&[usize]>, repeats: u32) -> Result<Measured, String> {
    // faer wants sorted CSC columns: build them through feral's triplet assembly.
    let csc =
        CscMatrix::from_triplets(m.n, &m.rows, &m.cols, &m.vals).map_err(|e| e.to_string())?;
    let a_sym = SymbolicSparseColMatRef::new_checked(m.n, m.n, &csc.col_ptr, None, &csc.row_idx);
    let a = SparseColMatRef::<usize, f64>::new(a_sym, &csc.values);
    let (fwd, inv): (Vec<usize>, Vec<usize>) = match order {
        Some(o) => {
            let mut inv = vec![0; o.len()];
            for (new, &old) in o.iter().enumerate() {
                inv[old] = new;
            }
            (o.to_vec(), inv)
        }
        None => (Vec::new(), Vec::new()),
    };
    let ordering = match order {
        Some(_) => SymmetricOrdering::Custom(faer::perm::PermRef::new_checked(&fwd, &inv, m.n)),
        None => SymmetricOrdering::Amd,
    };
    let t = Instant::now();
    // Supernodal always: faer's simplicial path is an LDLᵀ without any pivoting.
    let params = CholeskySymbolicParams {
        supernodal_flop_ratio_threshold:
            faer::sparse::linalg::SupernodalThreshold::FORCE_SUPERNODAL,
        ..Default::default()
    };
    let symbolic = factorize_symbolic_cholesky(a_sym, Side::Lower, ordering, params)
        .map_err(|e| format!("{e:?}"))?;
    let analysis_ms = t.elapsed().as_secs_f64() * 1e3;
    let req = symbolic
        .factorize_numeric_intranode_bunch_kaufman_req::<f64>(false, Parallelism::None)
        .map_err(|e| format!("{e:?}"))?;
    let mut buffer = GlobalPodBuffer::new(req);
    let mut values = vec![0.0; symbolic.len_values()];
    let mut subdiag = vec![0.0; m.n];
    let (mut pf, mut pi) = (vec![0usize; m.n], vec![0usize; m.n]);
    let mut times = Vec::new();
    for _ in 0..repeats {
        let t = Instant::now();
        let _ = symbolic.factorize_numeric_intranode_bunch_kaufman::<f64>(
            &mut values,
            &mut subdiag,
            &mut pf,
            &mut pi,
            a,
            Side::Lower,
            BunchKaufmanRegularization::default(),
            Parallelism::None,
            PodStack::new(&mut buffer),
        );
        times.push(t.elapsed().as_secs_f64() * 1e3);
    }
    // No delayed pivots: a zero pivot shows as a non-finite factor, which is a failure.
    if values.iter().chain(&subdiag).any(|v| !v.is_finite()) {
        return Err("the factor has non-finite entries (a zero pivot faer cannot delay)".into());
    }
    // Accuracy: solve A x = A·1 and report the relative backward error.
    let f = symbolic.factorize_numeric_intranode_bunch_kaufman::<f64>(
        &mut values,
        &mut subdiag,
        &mut pf,
        &mut pi,
        a,
        Side::Lower,
        BunchKaufmanRegularization::default(),
        Parallelism::None,
        PodStack::new(&mut buffer),
    );
    let b = multiply(m, &vec![1.0; m.n]);
    let mut x = faer::Mat::<f64>::from_fn(m.n, 1, |i, _| b[i]);
    let req = symbolic
        .solve_in_place_req::<f64>(1)
        .map_err(|e| format!("{e:?}"))?;
    let mut solve_buffer = GlobalPodBuffer::new(req);
    f.solve_in_place_with_conj(
        faer::Conj::No,
        x.as_mut(),
        Parallelism::None,
        PodStack::new(&mut solve_buffer),
    );
    let xs: Vec<f64> = (0..m.n).map(|i| x.read(i, 0)).collect();
    let error = backward_error(m, &xs, &b);
    Ok(Measured {
        analysis_ms,
        factor_ms: median(&mut times),
        factor_nnz: symbolic.len_values(),
        inertia: format!("- (backward error {error:.1e})"),
    })
}

/// `f(A) x` for the symmetric matrix stored as its lower triangle, `f` applied to every
/// entry (the identity for `A x`, `abs` with `x = 1` for the row sums of `|A|`).
fn multiply_with(m: &Lower, x: &[f64], f: impl Fn(f64) -> f64) -> Vec<f64> {
    let mut y = vec![0.0; m.n];
    for ((&r, &c), &v) in m.rows.iter().zip(&m.cols).zip(&m.vals) {
        let v = f(v);
        y[r] += v * x[c];
        if r != c {
            y[c] += v * x[r];
        }
    }
    y
}

/// `A x` for the symmetric matrix stored as its lower triangle.
fn multiply(m: &Lower, x: &[f64]) -> Vec<f64> {
    multiply_with(m, x, |v| v)
}

/// `‖A x − b‖∞ / (‖A‖∞ ‖x‖∞ + ‖b‖∞)`, infinite when `x` is not finite.
fn backward_error(m: &Lower, x: &[f64], b: &[f64]) -> f64 {
    if x.iter().any(|v| !v.is_finite()) {
        return f64::INFINITY;
    }
    let inf = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let residual: Vec<f64> = multiply(m, x).iter().zip(b).map(|(a, b)| a - b).collect();
    let norm = inf(&multiply_with(m, &vec![1.0; m.n], f64::abs));
    inf(&residual) / (norm * inf(x) + inf(b))
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The number of variables of the matrix at `mtx`, from the description beside it.
fn variables(mtx: &Path) -> Result<usize, String> {
    let json = mtx.with_extension("json");
    let text = std::fs::read_to_string(&json)
        .map_err(|e| format!("{}: cannot read the description: {e}", json.display()))?;
    let d: upright_ocp::kkt::KktDescription = serde_json::from_str(&text)
        .map_err(|e| format!("{}: not a KKT description: {e}", json.display()))?;
    Ok(d.blocks.variables)
}

/// Runs `upright bench kkt`.
pub fn run(args: &BenchArgs) -> Result<ExitCode, crate::CliError> {
    let dir = args
        .dir
        .as_ref()
        .ok_or("bench kkt needs --dir DIR (a folder `upright predict --kkt-dump DIR` wrote)")?;
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| format!("{}: cannot list: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "mtx"))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(format!(
            "{}: no .mtx files (write them with upright predict --kkt-dump)",
            dir.display()
        )
        .into());
    }
    println!(
        "| matrix | order | entries | solver, ordering | analysis ms | factorisation ms (median of {}) | factor entries | inertia (and backward error of A x = A·1) |",
        args.repeats
    );
    println!("|---|---:|---:|---|---:|---:|---:|---|");
    for f in &files {
        let m = read_mtx(f)?;
        let order = stage_order(&m, variables(f)?);
        let name = f
            .file_name()
            .map_or(String::new(), |s| s.to_string_lossy().into_owned());
        let candidates: Vec<(&str, Result<Measured, String>)> = vec![
            ("feral, ripopt's default", feral(&m, None, args.repeats)),
            (
                "feral, AMD",
                feral(&m, Some(OrderingMethod::Amd), args.repeats),
            ),
            (
                "feral, AMF",
                feral(&m, Some(OrderingMethod::Amf), args.repeats),
            ),
            (
                "feral, METIS",
                feral(&m, Some(OrderingMethod::MetisND), args.repeats),
            ),
            ("faer BK, AMD", faer_bk(&m, None, args.repeats)),
            (
                "faer BK, time stages",
                faer_bk(&m, Some(&order), args.repeats),
            ),
        ];
        for (label, r) in candidates {
            match r {
                Ok(x) => println!(
                    "| {name} | {} | {} | {label} | {:.2} | {:.2} | {} | {} |",
                    m.n,
                    m.vals.len(),
                    x.analysis_ms,
                    x.factor_ms,
                    x.factor_nnz,
                    x.inertia
                ),
                Err(e) => println!(
                    "| {name} | {} | {} | {label} | failed: {e} | | | |",
                    m.n,
                    m.vals.len()
                ),
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stage_order_puts_rows_after_their_last_variable() {
        // Variables 0, 1, 2; row 3 touches 0 and 1, row 4 touches 0 only.
        let m = Lower {
            n: 5,
            rows: vec![0, 1, 2, 3, 3, 4],
            cols: vec![0, 1, 2, 0, 1, 0],
            vals: vec![1.0; 6],
        };
        assert_eq!(stage_order(&m, 3), vec![0, 4, 1, 3, 2]);
    }
}
