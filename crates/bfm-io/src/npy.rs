//! Dense 2-D matrices as NumPy `.npy` files, so eigenvectors and descriptors open in
//! numpy (`np.load`).
//!
//! The format is small enough to handle here directly (no BLAS, no ndarray): a magic
//! string, a version, a Python-literal header dict and the raw values. Reading accepts
//! versions 1–3, `f8` and `f4` data (converted to `f64`) of either byte order, C or
//! Fortran order, and 2-D shapes (a 1-D array of length `n` reads as an `n × 1`
//! matrix). Writing produces version 1.0, C order, little endian `f8` or `f4`.
//! Non-finite values are rejected in both directions.

use std::io::{BufWriter, Read, Write};

use bfm_mesh::{Point3, PointCloud};

use crate::error::{plural, show_token, IoError, IoErrorKind};
use crate::sniff;

/// A dense row-major matrix of `f64`.
#[derive(Debug, Clone, PartialEq)]
pub struct DenseMatrix {
    rows: usize,
    cols: usize,
    data: Vec<f64>,
}

impl DenseMatrix {
    /// A `rows × cols` matrix from its values row after row.
    pub fn from_row_major(rows: usize, cols: usize, data: Vec<f64>) -> Result<Self, IoError> {
        match rows.checked_mul(cols) {
            Some(n) if n == data.len() => Ok(Self { rows, cols, data }),
            expected => Err(IoError::new(IoErrorKind::SizeMismatch {
                what: "matrix data",
                found: data.len(),
                expected: expected.unwrap_or(usize::MAX),
            })),
        }
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of columns.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// All values, row after row.
    pub fn data(&self) -> &[f64] {
        &self.data
    }

    /// Consumes the matrix and returns its row-major values.
    pub fn into_data(self) -> Vec<f64> {
        self.data
    }

    /// The value at (`row`, `col`), if inside the matrix.
    pub fn get(&self, row: usize, col: usize) -> Option<f64> {
        (row < self.rows && col < self.cols).then(|| self.data[row * self.cols + col])
    }

    /// Row `row`, if inside the matrix.
    pub fn row(&self, row: usize) -> Option<&[f64]> {
        (row < self.rows).then(|| &self.data[row * self.cols..(row + 1) * self.cols])
    }

    /// The first non-finite entry as an error.
    fn check_finite(&self) -> Result<(), IoError> {
        match self.data.iter().position(|x| !x.is_finite()) {
            Some(i) => Err(IoError::new(IoErrorKind::NonFiniteValue {
                row: i / self.cols,
                col: i % self.cols,
            })),
            None => Ok(()),
        }
    }
}

/// The element type of a written `.npy` file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NpyDtype {
    /// 64-bit float (`<f8`), exact.
    F64,
    /// 32-bit float (`<f4`), rounded; values beyond the `f32` range are rejected.
    F32,
}

const MAGIC: &[u8] = b"\x93NUMPY";

/// Reads a matrix from `reader`.
pub fn read<R: Read>(mut reader: R) -> Result<DenseMatrix, IoError> {
    let mut bytes = Vec::new();
    reader.read_to_end(&mut bytes)?;
    parse(&bytes)
}

/// Parses a `.npy` file held in memory.
pub fn parse(bytes: &[u8]) -> Result<DenseMatrix, IoError> {
    let (dict, data) = split_header(bytes).map_err(IoError::new)?;
    let header = Header::parse(dict).map_err(IoError::new)?;
    let n = header
        .rows
        .checked_mul(header.cols)
        .filter(|n| n.checked_mul(header.size).is_some());
    let Some(n) = n else {
        return Err(malformed("the shape is too large"));
    };
    if data.len() < n * header.size {
        return Err(IoError::new(IoErrorKind::Truncated(format!(
            "{n} values ({} bytes), found {} bytes",
            n * header.size,
            data.len()
        ))));
    }
    if data.len() > n * header.size {
        return Err(malformed(&format!(
            "{} of unexpected data after the {}",
            plural(data.len() - n * header.size, "byte", "bytes"),
            plural(n, "value", "values")
        )));
    }
    let values: Vec<f64> = data
        .chunks_exact(header.size)
        .map(|b| header.decode(b))
        .collect();
    let data = if header.fortran_order {
        let mut c_order = vec![0.0; n];
        for (i, &x) in values.iter().enumerate() {
            let (col, row) = (i / header.rows, i % header.rows);
            c_order[row * header.cols + col] = x;
        }
        c_order
    } else {
        values
    };
    let matrix = DenseMatrix::from_row_major(header.rows, header.cols, data)?;
    matrix.check_finite()?;
    Ok(matrix)
}

/// Parses an `n × 3` `.npy` array held in memory as a point cloud, one row per point.
///
/// ```
/// use bfm_io::npy::{self, DenseMatrix, NpyDtype};
/// let matrix = DenseMatrix::from_row_major(2, 3, vec![0.0, 0.0, 0.0, 1.0, 2.0, 3.0])?;
/// let mut bytes = Vec::new();
/// npy::write(&mut bytes, &matrix, NpyDtype::F32)?;
/// assert_eq!(npy::parse_cloud(&bytes)?.points()[1], bfm_mesh::Point3::new(1.0, 2.0, 3.0));
/// let wide = DenseMatrix::from_row_major(1, 4, vec![0.0; 4])?;
/// bytes.clear();
/// npy::write(&mut bytes, &wide, NpyDtype::F64)?;
/// assert_eq!(
///     npy::parse_cloud(&bytes).unwrap_err().to_string(),
///     "<input>: a point cloud is an n × 3 array (x, y, z per row); this one is 1 × 4"
/// );
/// # Ok::<(), bfm_io::IoError>(())
/// ```
pub fn parse_cloud(bytes: &[u8]) -> Result<PointCloud, IoError> {
    let matrix = parse(bytes)?;
    if matrix.cols != 3 {
        return Err(malformed(&format!(
            "a point cloud is an n × 3 array (x, y, z per row); this one is {} × {}",
            matrix.rows, matrix.cols
        )));
    }
    if matrix.rows == 0 {
        return Err(IoError::new(IoErrorKind::Empty {
            vertices: 0,
            faces: 0,
        }));
    }
    let points = matrix
        .data
        .chunks_exact(3)
        .map(|xyz| Point3::new(xyz[0], xyz[1], xyz[2]))
        .collect();
    Ok(PointCloud::new(points)?)
}

/// Writes `cloud` as an `n × 3` `.npy` array, one row per point.
pub fn write_cloud<W: Write>(
    writer: W,
    cloud: &PointCloud,
    dtype: NpyDtype,
) -> Result<(), IoError> {
    let data = cloud
        .points()
        .iter()
        .flat_map(|p| [p.x, p.y, p.z])
        .collect();
    write(
        writer,
        &DenseMatrix::from_row_major(cloud.n_points(), 3, data)?,
        dtype,
    )
}

/// Writes `matrix` as a version 1.0, C-order, little endian `.npy` file.
pub fn write<W: Write>(writer: W, matrix: &DenseMatrix, dtype: NpyDtype) -> Result<(), IoError> {
    matrix.check_finite()?;
    let descr = match dtype {
        NpyDtype::F64 => "<f8",
        NpyDtype::F32 => "<f4",
    };
    let mut dict = format!(
        "{{'descr': '{descr}', 'fortran_order': False, 'shape': ({}, {}), }}",
        matrix.rows, matrix.cols
    );
    // Pad with spaces so that the data starts at a multiple of 64 bytes.
    let unpadded = MAGIC.len() + 4 + dict.len() + 1;
    dict.extend(std::iter::repeat(' ').take((64 - unpadded % 64) % 64));
    dict.push('\n');
    let mut out = BufWriter::new(writer);
    out.write_all(MAGIC)?;
    out.write_all(&[1, 0])?;
    out.write_all(&(dict.len() as u16).to_le_bytes())?;
    out.write_all(dict.as_bytes())?;
    for (i, &x) in matrix.data.iter().enumerate() {
        match dtype {
            NpyDtype::F64 => out.write_all(&x.to_le_bytes())?,
            NpyDtype::F32 => {
                let y = x as f32;
                if !y.is_finite() {
                    return Err(IoError::new(IoErrorKind::Malformed(format!(
                        "matrix entry ({}, {}) = {x:e} does not fit in f32",
                        i / matrix.cols,
                        i % matrix.cols
                    ))));
                }
                out.write_all(&y.to_le_bytes())?;
            }
        }
    }
    out.flush()?;
    Ok(())
}

fn malformed(message: &str) -> IoError {
    IoError::new(IoErrorKind::Malformed(message.to_string()))
}

/// Splits a file into its header dict text and its data bytes.
fn split_header(bytes: &[u8]) -> Result<(&str, &[u8]), IoErrorKind> {
    if !bytes.starts_with(MAGIC) {
        return Err(IoErrorKind::Malformed(format!(
            "not a .npy file (missing \\x93NUMPY magic){}",
            sniff::hint(bytes, Some(sniff::Kind::Npy))
        )));
    }
    if bytes.len() < MAGIC.len() + 2 {
        return Err(IoErrorKind::Truncated("the format version".into()));
    }
    let (major, minor) = (bytes[6], bytes[7]);
    let (len_bytes, rest) = match major {
        1 => bytes[8..].split_at_checked(2),
        2 | 3 => bytes[8..].split_at_checked(4),
        _ => {
            return Err(IoErrorKind::Unsupported(format!(
                "npy version {major}.{minor}"
            )))
        }
    }
    .ok_or_else(|| IoErrorKind::Truncated("the header length".into()))?;
    let len = len_bytes
        .iter()
        .rev()
        .fold(0usize, |acc, &b| (acc << 8) | usize::from(b));
    let (dict, data) = rest
        .split_at_checked(len)
        .ok_or_else(|| IoErrorKind::Truncated(format!("a header of {len} bytes")))?;
    let dict = std::str::from_utf8(dict)
        .map_err(|_| IoErrorKind::Malformed("the header is not valid text".into()))?;
    Ok((dict, data))
}

/// What the header dict says about the data.
struct Header {
    rows: usize,
    cols: usize,
    /// Bytes per value (8 or 4).
    size: usize,
    big_endian: bool,
    fortran_order: bool,
}

impl Header {
    fn parse(text: &str) -> Result<Self, IoErrorKind> {
        let mut descr = None;
        let mut fortran_order = None;
        let mut shape = None;
        for (key, value) in Literal::new(text).dict()? {
            match (key.as_str(), value) {
                ("descr", Value::Str(s)) => descr = Some(s),
                ("fortran_order", Value::Bool(b)) => fortran_order = Some(b),
                ("shape", Value::Tuple(t)) => shape = Some(t),
                (key @ ("descr" | "fortran_order" | "shape"), _) => {
                    return Err(IoErrorKind::Malformed(format!(
                        "header entry `{key}` has the wrong type"
                    )))
                }
                _ => {}
            }
        }
        let missing = |key: &str| IoErrorKind::Malformed(format!("header has no `{key}` entry"));
        let descr = descr.ok_or_else(|| missing("descr"))?;
        let (big_endian, size) = match descr.as_str() {
            "<f8" => (false, 8),
            ">f8" => (true, 8),
            "<f4" => (false, 4),
            ">f4" => (true, 4),
            "=f8" => (cfg!(target_endian = "big"), 8),
            "=f4" => (cfg!(target_endian = "big"), 4),
            other => {
                return Err(IoErrorKind::Unsupported(format!(
                    "npy dtype `{}` (float64 and float32 are read)",
                    show_token(other.as_bytes())
                )))
            }
        };
        let (rows, cols) = match shape.ok_or_else(|| missing("shape"))?.as_slice() {
            &[rows, cols] => (rows, cols),
            &[n] => (n, 1),
            other => {
                return Err(IoErrorKind::Unsupported(format!(
                    "{}-dimensional array (2-D expected)",
                    other.len()
                )))
            }
        };
        Ok(Self {
            rows,
            cols,
            size,
            big_endian,
            fortran_order: fortran_order.ok_or_else(|| missing("fortran_order"))?,
        })
    }

    fn decode(&self, b: &[u8]) -> f64 {
        match (self.size, self.big_endian) {
            (8, false) => f64::from_le_bytes(b.try_into().unwrap_or_default()),
            (8, true) => f64::from_be_bytes(b.try_into().unwrap_or_default()),
            (_, false) => f32::from_le_bytes(b.try_into().unwrap_or_default()).into(),
            (_, true) => f32::from_be_bytes(b.try_into().unwrap_or_default()).into(),
        }
    }
}

/// A header value.
enum Value {
    Str(String),
    Bool(bool),
    Tuple(Vec<usize>),
}

/// A cursor over the Python-literal subset used by `.npy` headers.
struct Literal<'a> {
    rest: &'a str,
}

impl<'a> Literal<'a> {
    fn new(text: &'a str) -> Self {
        Self { rest: text }
    }

    fn error(&self, what: &str) -> IoErrorKind {
        IoErrorKind::Malformed(format!(
            "bad header: expected {what} at `{}`",
            show_token(self.rest.trim().as_bytes())
        ))
    }

    /// Skips whitespace and consumes `c` if it comes next.
    fn eat(&mut self, c: char) -> bool {
        self.rest = self.rest.trim_start();
        match self.rest.strip_prefix(c) {
            Some(rest) => {
                self.rest = rest;
                true
            }
            None => false,
        }
    }

    fn expect(&mut self, c: char) -> Result<(), IoErrorKind> {
        if self.eat(c) {
            Ok(())
        } else {
            Err(self.error(&format!("`{c}`")))
        }
    }

    /// `{ 'key': value, ... }` with an optional trailing comma.
    fn dict(&mut self) -> Result<Vec<(String, Value)>, IoErrorKind> {
        self.expect('{')?;
        let mut entries = Vec::new();
        while !self.eat('}') {
            let key = self.string()?;
            self.expect(':')?;
            entries.push((key, self.value()?));
            if !self.eat(',') {
                self.expect('}')?;
                break;
            }
        }
        if self.rest.trim().is_empty() {
            Ok(entries)
        } else {
            Err(self.error("the end of the header"))
        }
    }

    fn value(&mut self) -> Result<Value, IoErrorKind> {
        self.rest = self.rest.trim_start();
        if let Some(rest) = self.rest.strip_prefix("True") {
            self.rest = rest;
            Ok(Value::Bool(true))
        } else if let Some(rest) = self.rest.strip_prefix("False") {
            self.rest = rest;
            Ok(Value::Bool(false))
        } else if self.eat('(') {
            let mut items = Vec::new();
            while !self.eat(')') {
                items.push(self.integer()?);
                if !self.eat(',') {
                    self.expect(')')?;
                    break;
                }
            }
            Ok(Value::Tuple(items))
        } else {
            Ok(Value::Str(self.string()?))
        }
    }

    /// A quoted string without escapes.
    fn string(&mut self) -> Result<String, IoErrorKind> {
        self.rest = self.rest.trim_start();
        let quote = match self.rest.chars().next() {
            Some(q @ ('\'' | '"')) => q,
            _ => return Err(self.error("a quoted string")),
        };
        let body = &self.rest[1..];
        let end = body
            .find(quote)
            .ok_or_else(|| self.error("a closing quote"))?;
        self.rest = &body[end + 1..];
        Ok(body[..end].to_string())
    }

    fn integer(&mut self) -> Result<usize, IoErrorKind> {
        self.rest = self.rest.trim_start();
        let end = self
            .rest
            .find(|c: char| !c.is_ascii_digit())
            .unwrap_or(self.rest.len());
        let value = self.rest[..end]
            .parse()
            .map_err(|_| self.error("a dimension"))?;
        self.rest = &self.rest[end..];
        Ok(value)
    }
}
