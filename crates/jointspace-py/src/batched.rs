//! The binding's one batch engine: one core call over a single input or a batch `(..., item)`.
//!
//! Both users go through it: [`map_rows`] (model methods; every worker has a [`Workspace`]) and
//! `spatial::map_items` (model-free functions; no workspace). Arguments are read once here
//! (batch shapes checked, converted to C-contiguous float64 only when they are not already), a
//! single item takes a fast path without conversion or allocation, and every batch runs on the
//! core's [`for_each_index`]: on the calling thread with the GIL held below
//! [`PARALLEL_THRESHOLD`] rows, on rayon's threads with the GIL released above it.

use std::ops::DerefMut;
use std::sync::Mutex;

use jointspace::batch::{PARALLEL_THRESHOLD, for_each_index};
use jointspace::error::check_finite;
use jointspace::{Error, Model};
use numpy::{Element, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::convert::{IntoPy, f64_array, new_array, new_array_of, slice_mut, slice_mut_of, to_py_err};
use crate::model::PyModel;
use crate::workspace::Workspace;

/// Most inputs one call takes per row (q, qd, qdd, tau …).
pub const MAX_INPUTS: usize = 4;

/// The shape of one item of an input: a scalar, a vector (k,) or a matrix (r, c).
#[derive(Clone, Copy, Debug)]
pub enum Item {
    /// One number per item.
    Scalar,
    /// A vector of this length per item.
    Vector(usize),
    /// A matrix of these (rows, columns) per item.
    Matrix([usize; 2]),
}

impl Item {
    /// The item's dimensions (empty for a scalar).
    #[inline]
    pub fn dims(&self) -> &[usize] {
        match self {
            Item::Scalar => &[],
            Item::Vector(k) => std::slice::from_ref(k),
            Item::Matrix(rc) => rc,
        }
    }

    /// Numbers per item.
    #[inline]
    fn len(&self) -> usize {
        self.dims().iter().product()
    }
}

/// An input argument: the object, its name for errors, and the shape of one item.
#[derive(Clone, Copy)]
pub struct Input<'a, 'py> {
    /// The Python object (an array, a list, a number …).
    pub obj: &'a Bound<'py, PyAny>,
    /// Its name in error messages, e.g. `"q"`.
    pub name: &'a str,
    /// The shape of one item.
    pub item: Item,
}

/// A model method's argument: the object, its name for errors, and its row length.
pub type Arg<'a, 'py> = (&'a Bound<'py, PyAny>, &'a str, usize);

/// Anything that describes an [`Input`]: the model methods' `(obj, name, k)` or an `Input`.
pub trait AsInput<'py> {
    /// This argument as an input.
    fn input(&self) -> Input<'_, 'py>;
}

impl<'py> AsInput<'py> for Arg<'_, 'py> {
    fn input(&self) -> Input<'_, 'py> {
        Input {
            obj: self.0,
            name: self.1,
            item: Item::Vector(self.2),
        }
    }
}

impl<'py> AsInput<'py> for Input<'_, 'py> {
    fn input(&self) -> Input<'_, 'py> {
        *self
    }
}

/// The rows of one item, one slice per input.
type Rows<'s> = [&'s [f64]; MAX_INPUTS];

/// The fast path of the most common call: every input already a C-contiguous float64 array of
/// exactly one item's shape. Its data, without conversion or allocation; `None` otherwise.
#[inline]
fn single_item<'a, 'py: 'a, A: AsInput<'py>>(args: &'a [A]) -> Option<Rows<'a>> {
    let mut rows: Rows<'a> = [&[]; MAX_INPUTS];
    for (slot, arg) in rows.iter_mut().zip(args) {
        let input = arg.input();
        let array = input.obj.cast::<PyArrayDyn<f64>>().ok()?;
        // C order only: a Fortran-ordered matrix would be read transposed.
        let len = input.item.len();
        if len == 0 || !array.is_c_contiguous() || array.shape() != input.item.dims() {
            return None;
        }
        // SAFETY: a C-contiguous float64 array of exactly `len` (> 0) elements, borrowed for
        // 'a; the GIL is held for the whole call, so no Python code can write it meanwhile.
        *slot = unsafe { std::slice::from_raw_parts(array.data(), len) };
    }
    Some(rows)
}

/// The batch shape of an input of shape `shape` whose items have shape `item`, or a shape
/// error naming `name`.
pub fn batch_of(shape: &[usize], name: &str, item: &[usize]) -> jointspace::Result<Vec<usize>> {
    if shape.len() >= item.len() {
        let split = shape.len() - item.len();
        match shape[split..]
            .iter()
            .zip(item)
            .position(|(found, want)| found != want)
        {
            None => return Ok(shape[..split].to_vec()),
            Some(_) if item.len() == 1 && shape.len() == 1 => {
                return Err(Error::dimension(name, shape[0], item[0]));
            }
            Some(_) => {}
        }
    }
    let expected = item.iter().map(|d| format!(", {d}")).collect::<String>();
    let label = format!("{name} (shape {shape:?}, expected (...{expected}))");
    let split = shape.len().checked_sub(item.len());
    let mismatch = split.and_then(|s| {
        shape[s..]
            .iter()
            .zip(item)
            .enumerate()
            .find(|(_, (found, want))| found != want)
    });
    Err(match mismatch {
        Some((axis, (&found, &want))) => {
            Error::dimension(&format!("{label} axis -{}", item.len() - axis), found, want)
        }
        None => Error::dimension(&format!("{label} number of axes"), shape.len(), item.len()),
    })
}

/// The inputs of a batched call, read: converted arrays and their common batch shape.
pub struct Batch<'py> {
    arrays: Vec<Bound<'py, PyArrayDyn<f64>>>,
    widths: [usize; MAX_INPUTS],
    /// The leading (batch) shape shared by every input; empty for one item.
    pub shape: Vec<usize>,
}

impl<'py> Batch<'py> {
    /// Converts every input (`numpy.ascontiguousarray` when not already a C-contiguous
    /// float64 array) and checks that they share one batch shape.
    pub fn read<A: AsInput<'py>>(args: &[A]) -> PyResult<Batch<'py>> {
        debug_assert!(!args.is_empty() && args.len() <= MAX_INPUTS);
        let mut arrays = Vec::with_capacity(args.len());
        let mut widths = [0; MAX_INPUTS];
        let mut shape: Option<Vec<usize>> = None;
        let first = args[0].input().name;
        for (arg, width) in args.iter().zip(&mut widths) {
            let input = arg.input();
            let array = f64_array(input.obj, input.name)?;
            let batch = batch_of(array.shape(), input.name, input.item.dims()).py()?;
            match &shape {
                Some(common) if *common != batch => {
                    return Err(to_py_err(Error::invalid_argument(
                        input.name,
                        format!("has batch shape {batch:?}, but {first} has {common:?}"),
                    )));
                }
                Some(_) => {}
                None => shape = Some(batch),
            }
            *width = input.item.len();
            arrays.push(array);
        }
        Ok(Batch {
            arrays,
            widths,
            shape: shape.unwrap_or_default(),
        })
    }

    /// The first NaN or infinity of any input, as the error of its item (`NonFinite`, the
    /// index within the item) and the item's number. One pass over each input, on this thread.
    fn first_non_finite(&self, inputs: &[Input<'_, '_>]) -> PyResult<Option<(Error, usize)>> {
        for ((array, input), &width) in self.arrays.iter().zip(inputs).zip(&self.widths) {
            // SAFETY: the GIL is held; `f64_array` made the array contiguous.
            let values = unsafe { array.as_slice()? };
            if let Some(at) = values.iter().position(|v| !v.is_finite()) {
                let width = width.max(1);
                let error = Error::NonFinite {
                    name: input.name.to_owned(),
                    index: at % width,
                    value: values[at],
                };
                return Ok(Some((error, at / width)));
            }
        }
        Ok(None)
    }

    /// Number of items.
    pub fn rows(&self) -> usize {
        self.shape.iter().product()
    }

    /// Whether the batch runs on rayon's threads with the GIL released: the core engine's
    /// own rule (at least [`PARALLEL_THRESHOLD`] rows of `per_row` items, a non-empty output).
    fn parallel(&self, out_len: usize, per_row: usize) -> bool {
        self.rows() / per_row >= PARALLEL_THRESHOLD && out_len > 0
    }

    /// Runs `f(workspace, k, rows, out_row)` for every item k on the core engine, the output
    /// rows being `out_len` long and `per_row` items making one row of the engine (so that a
    /// row costs about as much for every caller; the last `items % per_row` run on the calling
    /// thread after the others). On the calling thread (GIL held) it uses `lent`, the caller's
    /// own workspace, when given; the workers of a parallel batch each `make` one. An input
    /// that is one item (no batch shape) is one call, its errors without a row.
    #[allow(clippy::too_many_arguments)]
    pub fn run<T, W, M, F>(
        &self,
        out: &mut [T],
        out_len: usize,
        per_row: usize,
        lent: Option<&mut W>,
        make: M,
        f: F,
    ) -> PyResult<()>
    where
        T: Send,
        W: Send,
        M: Fn() -> W + Sync,
        F: Fn(&mut W, usize, &[&[f64]], &mut [T]) -> jointspace::Result<()> + Sync,
    {
        let items = self.rows();
        let rows = items / per_row;
        let widths = &self.widths;
        let count = self.arrays.len();
        let item = |inputs: &[&[f64]], work: &mut W, k: usize, o: &mut [T]| {
            let mut row: Rows<'_> = [&[]; MAX_INPUTS];
            for ((slot, input), &w) in row.iter_mut().zip(inputs).zip(widths) {
                *slot = &input[k * w..(k + 1) * w];
            }
            f(work, k, &row[..count], o)
        };
        let (head, tail) = out.split_at_mut(rows * per_row * out_len);
        let mut engine = |inputs: &[&[f64]], lent: Option<&mut W>| {
            let lent = Mutex::new(lent);
            for_each_index(
                rows,
                head,
                per_row * out_len,
                || match lent.lock().map(|mut l| l.take()) {
                    Ok(Some(work)) => Lent::Borrowed(work),
                    _ => Lent::Owned(make()),
                },
                |work, r, o| {
                    (0..per_row).try_for_each(|i| {
                        item(
                            inputs,
                            work,
                            r * per_row + i,
                            &mut o[i * out_len..(i + 1) * out_len],
                        )
                    })
                },
            )
        };
        if !self.parallel(out_len, per_row) {
            let mut inputs: Rows<'_> = [&[]; MAX_INPUTS];
            for (slot, array) in inputs.iter_mut().zip(&self.arrays) {
                // SAFETY: the GIL is held for the whole call (the batch runs on this thread), so
                // no Python code can write the array; `f64_array` made it contiguous.
                *slot = unsafe { array.as_slice()? };
            }
            let inputs = &inputs[..count];
            let mut work = lent.map_or_else(|| Lent::Owned(make()), Lent::Borrowed);
            if self.shape.is_empty() {
                return f(&mut work, 0, inputs, out).py();
            }
            engine(inputs, Some(&mut *work)).py()?;
            return rest(inputs, &mut *work, rows * per_row, items, out_len, tail, &item).py();
        }
        // Borrow tracking where the GIL is released: Python threads may run meanwhile.
        let readonly: Vec<_> = self.arrays.iter().map(|a| a.readonly()).collect();
        let mut inputs: Rows<'_> = [&[]; MAX_INPUTS];
        for (slot, array) in inputs.iter_mut().zip(&readonly) {
            *slot = array.as_slice()?;
        }
        let inputs = &inputs[..count];
        self.arrays[0]
            .py()
            .detach(|| {
                engine(inputs, None)?;
                if tail.is_empty() {
                    return Ok(());
                }
                rest(inputs, &mut make(), rows * per_row, items, out_len, tail, &item)
            })
            .py()
    }
}

/// Items `start..items` (fewer than one engine row) into `out`, in order, on this thread.
fn rest<T, W>(
    inputs: &[&[f64]],
    work: &mut W,
    start: usize,
    items: usize,
    out_len: usize,
    out: &mut [T],
    item: &impl Fn(&[&[f64]], &mut W, usize, &mut [T]) -> jointspace::Result<()>,
) -> jointspace::Result<()> {
    (start..items).try_for_each(|k| {
        let o = (k - start) * out_len;
        item(inputs, work, k, &mut out[o..o + out_len])
    })
}

/// A worker's workspace: the caller's own (lent on the calling thread) or a new one.
enum Lent<'a, W> {
    Borrowed(&'a mut W),
    Owned(W),
}

impl<W> std::ops::Deref for Lent<'_, W> {
    type Target = W;
    fn deref(&self) -> &W {
        match self {
            Lent::Borrowed(w) => w,
            Lent::Owned(w) => w,
        }
    }
}

impl<W> DerefMut for Lent<'_, W> {
    fn deref_mut(&mut self) -> &mut W {
        match self {
            Lent::Borrowed(w) => w,
            Lent::Owned(w) => w,
        }
    }
}

/// Evaluates `f(model, workspace, rows, out)` on inputs of shape `(..., kᵢ)` that share one
/// batch shape; the output has shape `(...,) + tail`. A single item and a small batch use the
/// model's own workspace with the GIL held; a large batch runs on Rust threads with the GIL
/// released, one workspace per worker.
pub fn map_rows<'py, F>(
    slf: &Bound<'py, PyModel>,
    args: &[Arg<'_, 'py>],
    tail: &[usize],
    f: F,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>>
where
    F: Fn(&Model, &mut Workspace, &[&[f64]], &mut [f64]) -> jointspace::Result<()> + Sync,
{
    let py = slf.py();
    if let Some(rows) = single_item(args) {
        let out = new_array(py, &[], tail);
        let mut this = slf.borrow_mut();
        let PyModel { model, work, .. } = &mut *this;
        f(model, work, &rows[..args.len()], slice_mut(&out)).py()?;
        return Ok(out);
    }
    map_batch(slf, args, tail, &f)
}

/// [`map_rows`] for a call with several results: `f` writes one packed row (the results'
/// items one after another), returned as one array per result, of shape `(...,) + tails[i]`.
/// The rows are copied into the result arrays in Rust, so no Python code runs to split them.
pub fn map_rows_split<'py, F>(
    slf: &Bound<'py, PyModel>,
    args: &[Arg<'_, 'py>],
    tails: &[&[usize]],
    f: F,
) -> PyResult<Vec<Bound<'py, PyArrayDyn<f64>>>>
where
    F: Fn(&Model, &mut Workspace, &[&[f64]], &mut [f64]) -> jointspace::Result<()> + Sync,
{
    let py = slf.py();
    let lens: Vec<usize> = tails.iter().map(|t| t.iter().product()).collect();
    let width: usize = lens.iter().sum();
    let (batch, packed_array, packed_row);
    let packed: &[f64] = if let Some(rows) = single_item(args) {
        let mut row = vec![0.0; width];
        let mut this = slf.borrow_mut();
        let PyModel { model, work, .. } = &mut *this;
        f(model, work, &rows[..args.len()], &mut row).py()?;
        batch = Vec::new();
        packed_row = row;
        &packed_row
    } else {
        packed_array = map_batch(slf, args, &[width], &f)?;
        let shape = packed_array.shape();
        batch = shape[..shape.len() - 1].to_vec();
        slice_mut(&packed_array)
    };
    let parts: Vec<_> = tails.iter().map(|tail| new_array(py, &batch, tail)).collect();
    let mut start = 0;
    for (part, &len) in parts.iter().zip(&lens) {
        let out = slice_mut(part);
        for (o, row) in out.chunks_exact_mut(len).zip(packed.chunks_exact(width)) {
            o.copy_from_slice(&row[start..start + len]);
        }
        start += len;
    }
    Ok(parts)
}

/// The batch part of [`map_rows`], kept out of line so that the single-item path stays small.
#[inline(never)]
fn map_batch<'py, F>(
    slf: &Bound<'py, PyModel>,
    args: &[Arg<'_, 'py>],
    tail: &[usize],
    f: &F,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>>
where
    F: Fn(&Model, &mut Workspace, &[&[f64]], &mut [f64]) -> jointspace::Result<()> + Sync,
{
    let py = slf.py();
    let batch = Batch::read(args)?;
    let out_len: usize = tail.iter().product();
    let out = new_array(py, &batch.shape, tail);
    let out_slice = slice_mut(&out);
    let mut run = |model: &Model, lent: Option<&mut Workspace>| {
        batch.run(
            out_slice,
            out_len,
            1,
            lent,
            || Workspace::new(model),
            |w, _, rows, o| f(model, w, rows, o),
        )
    };
    if batch.parallel(out_len, 1) {
        let model = std::sync::Arc::clone(&slf.borrow().model);
        run(&model, None)?;
    } else {
        let mut this = slf.borrow_mut();
        let PyModel { model, work, .. } = &mut *this;
        run(model, Some(work))?;
    }
    Ok(out)
}

/// Items of a model-free function that make one row of the engine: a spatial item (a
/// rotation, a quaternion product) costs about 1/32 of a model row (an FK or RNEA call), so a
/// model-free batch goes parallel from 64 × 32 = 2048 items (measured: below that, rayon's
/// start-up costs more than it saves).
pub const ITEMS_PER_ROW: usize = 32;

/// Evaluates `f(rows, out)` for every item of inputs (model-free: no workspace) sharing one
/// batch shape; the output, of element type `T`, has shape `batch + out`. With `finite`, every
/// input is checked for NaN and infinities first. Errors pass through `label(error, batch, k)`
/// with the batch shape and the item k they come from.
pub fn map_free<'py, T, L, F>(
    py: Python<'py>,
    inputs: &[Input<'_, 'py>],
    out: &[usize],
    finite: bool,
    label: L,
    f: F,
) -> PyResult<Bound<'py, PyArrayDyn<T>>>
where
    T: Element + Send,
    L: Fn(Error, &[usize], usize) -> Error + Sync,
    F: Fn(&[&[f64]], &mut [T]) -> jointspace::Result<()> + Sync,
{
    if let Some(rows) = single_item(inputs) {
        let rows = &rows[..inputs.len()];
        if finite {
            for (input, row) in inputs.iter().zip(rows) {
                check_finite(input.name, row).py()?;
            }
        }
        let result = new_array_of::<T>(py, &[], out);
        f(rows, slice_mut_of(&result)).py()?;
        return Ok(result);
    }
    let batch = Batch::read(inputs)?;
    if finite && let Some((error, k)) = batch.first_non_finite(inputs)? {
        return Err(to_py_err(label(error, &batch.shape, k)));
    }
    let result = new_array_of::<T>(py, &batch.shape, out);
    let out_len: usize = out.iter().product();
    batch.run(
        slice_mut_of(&result),
        out_len,
        ITEMS_PER_ROW,
        None,
        || (),
        |_, k, rows, o| f(rows, o).map_err(|e| label(e, &batch.shape, k)),
    )?;
    Ok(result)
}
