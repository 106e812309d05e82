//! Parquet I/O shared by every stage: deterministic writing, self-describing footers, typed
//! column access with errors that name the file and the column.

use std::collections::BTreeMap;
use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use arrow_array::{Array, ArrayRef, FixedSizeListArray, Float32Array, Float64Array, RecordBatch};
use arrow_schema::{ArrowError, DataType, Field};
use parquet::arrow::ArrowWriter;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::basic::Compression;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::{EnabledStatistics, WriterProperties};

/// Footer metadata keys; every artifact carries them so a file is self-describing in Polars
/// (`pl.read_parquet_schema` / pyarrow's `schema.metadata`).
pub const META_STAGE: &str = "celltopo.stage";
pub const META_VERSION: &str = "celltopo.version";
pub const META_PARAMS: &str = "celltopo.params";
pub const META_INPUTS: &str = "celltopo.inputs";
pub const META_KEY: &str = "celltopo.key";

#[derive(Debug, thiserror::Error)]
pub enum TableError {
    #[error("{path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{path}: {source}")]
    Parquet { path: PathBuf, source: parquet::errors::ParquetError },
    #[error("{path}: {source}")]
    Arrow { path: PathBuf, source: ArrowError },
    #[error("{path}: column `{column}` is missing (columns present: {present})")]
    MissingColumn { path: PathBuf, column: String, present: String },
    #[error("{path}: column `{column}` has type {found}, expected {expected}")]
    WrongType { path: PathBuf, column: String, found: String, expected: String },
    #[error("{path}: column `{column}`, row {row}: {message}")]
    BadValue { path: PathBuf, column: String, row: usize, message: String },
    #[error("{path}: the file is empty; expected {expected}")]
    Empty { path: PathBuf, expected: &'static str },
    #[error(transparent)]
    Output(#[from] crate::output::OutputError),
}

/// Writer settings fixed once so that identical tables give identical bytes: one codec, no
/// page-index or bloom-filter variations, a row group size independent of the machine.
fn writer_properties(metadata: &BTreeMap<String, String>) -> WriterProperties {
    WriterProperties::builder()
        // Not the parquet crate's version string: bytes must not change with a dependency bump.
        .set_created_by("celltopo".into())
        .set_compression(Compression::SNAPPY)
        .set_statistics_enabled(EnabledStatistics::Chunk)
        .set_max_row_group_row_count(Some(1 << 20))
        .set_key_value_metadata(Some(metadata.iter().map(|(k, v)| KeyValue::new(k.clone(), v.clone())).collect()))
        .build()
}

/// Writes `batch` to `path` (overwriting) with `metadata` in the footer, not fsynced: a store
/// task's output is made durable by the driver's publish (as the store's `Durability` says), a
/// standalone output by [`write_parquet_atomically`].
pub fn write_parquet(path: &Path, batch: &RecordBatch, metadata: &BTreeMap<String, String>) -> Result<(), TableError> {
    write_parquet_file(path, batch, metadata).map(drop)
}

fn write_parquet_file(path: &Path, batch: &RecordBatch, metadata: &BTreeMap<String, String>) -> Result<File, TableError> {
    let io = |source| TableError::Io { path: path.to_path_buf(), source };
    let file = File::create(path).map_err(io)?;
    let mut writer = ArrowWriter::try_new(file, batch.schema(), Some(writer_properties(metadata)))
        .map_err(|source| TableError::Parquet { path: path.to_path_buf(), source })?;
    writer.write(batch).map_err(|source| TableError::Parquet { path: path.to_path_buf(), source })?;
    writer.into_inner().map_err(|source| TableError::Parquet { path: path.to_path_buf(), source })
}

/// Writes to a temporary file beside `path` and renames it into place, so a standalone stage
/// run never leaves a partial file where a complete one is expected. `path` may be a link (its
/// target is written) but not a device, FIFO or folder (`output`).
pub fn write_parquet_atomically(path: &Path, batch: &RecordBatch, metadata: &BTreeMap<String, String>) -> Result<(), TableError> {
    let path = &crate::output::file_target(path)?;
    let dir = match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => Path::new("."),
    };
    let temporary = crate::output::temporary_file_in(dir, ".tmp-", ".parquet")?;
    let file = write_parquet_file(temporary.path(), batch, metadata)?;
    file.sync_all().map_err(|source| TableError::Io { path: temporary.path().to_path_buf(), source })?;
    temporary.persist(path).map_err(|e| TableError::Io { path: path.to_path_buf(), source: e.error })?;
    Ok(())
}

/// The key-value metadata of a Parquet footer, read without decoding any rows: of a `File`, or
/// of bytes in memory (`bytes::Bytes`, as an archive member is).
pub fn footer_metadata<R: parquet::file::reader::ChunkReader>(reader: &R) -> Result<BTreeMap<String, String>, parquet::errors::ParquetError> {
    let metadata = parquet::file::metadata::ParquetMetaDataReader::new().parse_and_finish(reader)?;
    Ok(key_value_map(metadata.file_metadata().key_value_metadata()))
}

fn key_value_map(pairs: Option<&Vec<KeyValue>>) -> BTreeMap<String, String> {
    pairs.map(|kvs| kvs.iter().map(|kv| (kv.key.clone(), kv.value.clone().unwrap_or_default())).collect()).unwrap_or_default()
}

/// A whole Parquet file in memory: its rows as one batch, and its footer metadata.
pub struct Table {
    pub path: PathBuf,
    pub batch: RecordBatch,
    pub metadata: BTreeMap<String, String>,
}

impl Table {
    /// Reads a Parquet file, or a directory of Parquet parts as Dask, SpatialData
    /// (`points/<name>/points.parquet/part.N.parquet`) and Spark write them: every `*.parquet`
    /// file in it, in natural order of their names (part.2 before part.10), as one table. The
    /// footer metadata is the first part's.
    pub fn read(path: &Path) -> Result<Table, TableError> {
        if path.is_dir() {
            return Table::read_parts(path);
        }
        let ParquetBatches { schema, batches, metadata } = read_parquet_batches(path)?;
        let batch = arrow_select_concat(&schema, &batches).map_err(|source| TableError::Arrow { path: path.to_path_buf(), source })?;
        Ok(Table { path: path.to_path_buf(), batch, metadata })
    }

    fn read_parts(directory: &Path) -> Result<Table, TableError> {
        let parts = parquet_parts(directory)?;
        let Some(first) = parts.first() else {
            return Err(TableError::Empty { path: directory.to_path_buf(), expected: "a Parquet file or a directory of *.parquet parts" });
        };
        let ParquetBatches { schema, mut batches, metadata } = read_parquet_batches(first)?;
        for part in &parts[1..] {
            let ParquetBatches { schema: part_schema, batches: part_batches, .. } = read_parquet_batches(part)?;
            if part_schema.fields() != schema.fields() {
                return Err(TableError::BadValue {
                    path: part.clone(),
                    column: String::new(),
                    row: 0,
                    message: format!("its columns differ from the first part's ({}): {part_schema} against {schema}", first.display()),
                });
            }
            batches.extend(part_batches);
        }
        let batch = arrow_select_concat(&schema, &batches).map_err(|source| TableError::Arrow { path: directory.to_path_buf(), source })?;
        Ok(Table { path: directory.to_path_buf(), batch, metadata })
    }

    /// Reads a CSV file with a header row (e.g. positions segmented from microscopy): a column
    /// whose every value parses as a number becomes Float64, any other column Utf8; an empty cell
    /// is null.
    pub fn read_csv(path: &Path) -> Result<Table, TableError> {
        let bytes = std::fs::read(path).map_err(|source| TableError::Io { path: path.to_path_buf(), source })?;
        Table::parse_csv(path, &bytes)
    }

    /// Parses CSV bytes; `path` names them in messages.
    pub fn parse_csv(path: &Path, bytes: &[u8]) -> Result<Table, TableError> {
        if bytes.iter().all(u8::is_ascii_whitespace) {
            return Err(TableError::Empty { path: path.to_path_buf(), expected: "a CSV file with a header row" });
        }
        let bad = |row: usize, column: &str, message: String| TableError::BadValue { path: path.to_path_buf(), column: column.into(), row, message };
        let mut reader = csv::ReaderBuilder::new().trim(csv::Trim::All).from_reader(bytes);
        let headers: Vec<String> = reader.headers().map_err(|e| bad(0, "", format!("bad CSV header: {e}")))?.iter().map(String::from).collect();
        let mut cells: Vec<Vec<String>> = vec![Vec::new(); headers.len()];
        for (row, record) in reader.records().enumerate() {
            let record = record.map_err(|e| bad(row, "", format!("bad CSV record: {e}")))?;
            for (column, value) in record.iter().enumerate() {
                cells[column].push(value.to_string());
            }
        }
        let mut fields = Vec::with_capacity(headers.len());
        let mut columns: Vec<ArrayRef> = Vec::with_capacity(headers.len());
        for (name, values) in headers.iter().zip(cells) {
            // An empty cell is CSV's null (what pandas writes for NaN and None): a reader that
            // needs a value names its row, one that allows nulls (a label's phase) sees none.
            let present = |v: &String| !v.is_empty();
            let nullable = !values.iter().all(present);
            let numbers: Option<Vec<Option<f64>>> = values.iter().map(|v| if present(v) { v.parse::<f64>().ok().map(Some) } else { Some(None) }).collect();
            match numbers {
                // A column with no rows stays numeric (a header-only diagram or positions file).
                Some(numbers) if values.is_empty() || values.iter().any(present) => {
                    fields.push(Field::new(name, DataType::Float64, nullable));
                    columns.push(Arc::new(Float64Array::from(numbers)));
                }
                _ => {
                    fields.push(Field::new(name, DataType::Utf8, nullable));
                    let text: Vec<Option<String>> = values.into_iter().map(|v| Some(v).filter(present)).collect();
                    columns.push(Arc::new(arrow_array::StringArray::from(text)));
                }
            }
        }
        let batch = RecordBatch::try_new(Arc::new(arrow_schema::Schema::new(fields)), columns)
            .map_err(|source| TableError::Arrow { path: path.to_path_buf(), source })?;
        Ok(Table { path: path.to_path_buf(), batch, metadata: BTreeMap::new() })
    }

    /// Reads Parquet, or CSV when the file name ends in `.csv`.
    pub fn read_any(path: &Path) -> Result<Table, TableError> {
        if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv")) { Table::read_csv(path) } else { Table::read(path) }
    }

    /// The table with column `from` called `to` (a user's id or vector column under the name a
    /// stage reads); a column already called `to` is dropped first.
    pub fn rename_column(&mut self, from: &str, to: &str) -> Result<(), TableError> {
        if from == to {
            return Ok(());
        }
        self.column(from)?;
        let schema = self.batch.schema();
        let (mut fields, mut columns) = (Vec::new(), Vec::new());
        for (field, column) in schema.fields().iter().zip(self.batch.columns()) {
            if field.name() == to {
                continue;
            }
            let name = if field.name() == from { to } else { field.name().as_str() };
            fields.push(field.as_ref().clone().with_name(name));
            columns.push(column.clone());
        }
        self.batch = RecordBatch::try_new(Arc::new(arrow_schema::Schema::new(fields)), columns)
            .map_err(|source| TableError::Arrow { path: self.path.clone(), source })?;
        Ok(())
    }

    /// Replaces a column (e.g. cell type names mapped to indices).
    pub fn replace_column(&mut self, name: &str, column: ArrayRef) -> Result<(), TableError> {
        let schema = self.batch.schema();
        let index = schema.index_of(name).map_err(|source| TableError::Arrow { path: self.path.clone(), source })?;
        let mut fields: Vec<Field> = schema.fields().iter().map(|f| f.as_ref().clone()).collect();
        fields[index] = Field::new(name, column.data_type().clone(), false);
        let mut columns = self.batch.columns().to_vec();
        columns[index] = column;
        self.batch = RecordBatch::try_new(Arc::new(arrow_schema::Schema::new(fields)), columns)
            .map_err(|source| TableError::Arrow { path: self.path.clone(), source })?;
        Ok(())
    }

    pub fn num_rows(&self) -> usize {
        self.batch.num_rows()
    }

    pub fn has_column(&self, name: &str) -> bool {
        self.batch.schema().index_of(name).is_ok()
    }

    pub fn column(&self, name: &str) -> Result<&ArrayRef, TableError> {
        let schema = self.batch.schema();
        match schema.index_of(name) {
            Ok(index) => Ok(self.batch.column(index)),
            Err(_) => Err(TableError::MissingColumn {
                path: self.path.clone(),
                column: name.into(),
                present: schema.fields().iter().map(|f| f.name().as_str()).collect::<Vec<_>>().join(", "),
            }),
        }
    }

    fn typed<'a, T: 'static>(&'a self, name: &str, expected: &str) -> Result<&'a T, TableError> {
        let column = self.column(name)?;
        column.as_any().downcast_ref::<T>().ok_or_else(|| TableError::WrongType {
            path: self.path.clone(),
            column: name.into(),
            found: column.data_type().to_string(),
            expected: expected.into(),
        })
    }

    /// A column of any primitive numeric type with its values as f64 (a null's slot holds
    /// whatever Arrow left there).
    fn numeric_column(&self, name: &str) -> Result<(&ArrayRef, Vec<f64>), TableError> {
        let column = self.column(name)?;
        let cast = arrow_cast_f64(column).ok_or_else(|| TableError::WrongType {
            path: self.path.clone(),
            column: name.into(),
            found: column.data_type().to_string(),
            expected: "a number".into(),
        })?;
        Ok((column, cast))
    }

    /// A column of any primitive numeric type, as f64, refusing nulls.
    pub fn f64_column(&self, name: &str) -> Result<Vec<f64>, TableError> {
        let (column, values) = self.numeric_column(name)?;
        self.no_nulls(name, column)?;
        Ok(values)
    }

    /// A column of any primitive numeric type, as f64, whose nulls stay `None`.
    pub fn nullable_f64_column(&self, name: &str) -> Result<Vec<Option<f64>>, TableError> {
        let (column, values) = self.numeric_column(name)?;
        Ok(values.into_iter().enumerate().map(|(row, v)| column.is_valid(row).then_some(v)).collect())
    }

    /// A column of non-negative integers, as u64, refusing nulls, negatives and fractions.
    pub fn u64_column(&self, name: &str) -> Result<Vec<u64>, TableError> {
        let values = self.f64_column(name)?;
        values
            .iter()
            .enumerate()
            .map(|(row, &v)| {
                if v >= 0.0 && v.fract() == 0.0 && v < 2f64.powi(53) {
                    Ok(v as u64)
                } else {
                    Err(TableError::BadValue { path: self.path.clone(), column: name.into(), row, message: format!("{v} is not a non-negative integer") })
                }
            })
            .collect()
    }

    /// Whether column `name` holds text: Utf8, LargeUtf8 or Utf8View (as Polars writes), or a
    /// dictionary of those (a pandas categorical, as AnnData and SpatialData write cell types).
    pub fn is_text_column(&self, name: &str) -> Result<bool, TableError> {
        let text = |t: &DataType| matches!(t, DataType::Utf8 | DataType::LargeUtf8 | DataType::Utf8View);
        Ok(match self.column(name)?.data_type() {
            DataType::Dictionary(_, values) => text(values),
            other => text(other),
        })
    }

    /// A text column (see `is_text_column`) whose nulls stay `None`.
    pub fn nullable_string_column(&self, name: &str) -> Result<Vec<Option<String>>, TableError> {
        use arrow_array::cast::AsArray;
        let column = self.column(name)?;
        let wrong_type = || TableError::WrongType {
            path: self.path.clone(),
            column: name.into(),
            found: column.data_type().to_string(),
            expected: "text (Utf8, or a dictionary of Utf8)".into(),
        };
        if let Some(dictionary) = column.as_any_dictionary_opt() {
            let names = plain_strings(dictionary.values().as_ref()).ok_or_else(wrong_type)?;
            let keys = dictionary.normalized_keys();
            return Ok((0..column.len()).map(|row| if column.is_null(row) { None } else { names[keys[row]].clone() }).collect());
        }
        plain_strings(column.as_ref()).ok_or_else(wrong_type)
    }

    /// A text column as it is, or an integer column as decimal text (cluster ids, sample ids).
    pub fn string_or_number_column(&self, name: &str) -> Result<Vec<String>, TableError> {
        if self.is_text_column(name)? { self.string_column(name) } else { Ok(self.u64_column(name)?.iter().map(u64::to_string).collect()) }
    }

    pub fn string_column(&self, name: &str) -> Result<Vec<String>, TableError> {
        self.no_nulls(name, self.column(name)?)?;
        Ok(self.nullable_string_column(name)?.into_iter().map(Option::unwrap_or_default).collect())
    }

    /// [`Table::vector_column`], refusing a NaN or infinite value with its row and position:
    /// for the inputs of a reduction, a clustering or a classifier, where one would spoil all.
    pub fn finite_vector_column(&self, name: &str) -> Result<(usize, Vec<f32>), TableError> {
        let (width, values) = self.vector_column(name)?;
        match values.iter().position(|v| !v.is_finite()) {
            Some(at) => Err(TableError::BadValue {
                path: self.path.clone(),
                column: name.into(),
                row: at / width.max(1),
                message: format!("value {} of the vector is {}; every value must be finite", at % width.max(1), values[at]),
            }),
            None => Ok((width, values)),
        }
    }

    /// A column of equal-length float vectors as (width, flat row-major values): a
    /// `FixedSizeList` (what the stages write, and Polars' `Array`) or a `List` / `LargeList`
    /// whose rows all have the same length (what Polars' `List` and pandas write), of Float32
    /// or Float64 (narrowed to f32, the precision every vector stage computes in).
    pub fn vector_column(&self, name: &str) -> Result<(usize, Vec<f32>), TableError> {
        use arrow_array::cast::AsArray;
        let column = self.column(name)?;
        self.no_nulls(name, column)?;
        let wrong = || TableError::WrongType {
            path: self.path.clone(),
            column: name.into(),
            found: column.data_type().to_string(),
            expected: "a FixedSizeList or List of Float32 or Float64".into(),
        };
        let floats = |values: &ArrayRef| -> Result<Vec<f32>, TableError> {
            if values.null_count() > 0 {
                return Err(TableError::BadValue { path: self.path.clone(), column: name.into(), row: 0, message: "a vector holds a null".into() });
            }
            match values.data_type() {
                DataType::Float32 => Ok(values.as_primitive::<arrow_array::types::Float32Type>().values().to_vec()),
                DataType::Float64 => Ok(values.as_primitive::<arrow_array::types::Float64Type>().values().iter().map(|&v| v as f32).collect()),
                _ => Err(wrong()),
            }
        };
        let equal_rows = |lengths: Vec<usize>| -> Result<usize, TableError> {
            let width = lengths.first().copied().unwrap_or(0);
            match lengths.iter().position(|&l| l != width) {
                Some(row) => Err(TableError::BadValue {
                    path: self.path.clone(),
                    column: name.into(),
                    row,
                    message: format!("a vector of {} values where row 0 has {width}", lengths[row]),
                }),
                None => Ok(width),
            }
        };
        match column.data_type() {
            DataType::FixedSizeList(..) => {
                let list = column.as_fixed_size_list();
                let width = list.value_length() as usize;
                let start = list.offset() * width;
                Ok((width, floats(&list.values().slice(start, list.len() * width))?))
            }
            DataType::List(_) => {
                let (lengths, values) = list_values(column.as_list::<i32>());
                Ok((equal_rows(lengths)?, floats(&values)?))
            }
            DataType::LargeList(_) => {
                let (lengths, values) = list_values(column.as_list::<i64>());
                Ok((equal_rows(lengths)?, floats(&values)?))
            }
            _ => Err(wrong()),
        }
    }

    /// A `FixedSizeList` column of numbers (any integer or float type) as one vector per row.
    pub fn fixed_list_f64_column(&self, name: &str) -> Result<Vec<Vec<f64>>, TableError> {
        let list: &FixedSizeListArray = self.typed(name, "FixedSizeList<number>")?;
        self.no_nulls(name, list)?;
        (0..list.len())
            .map(|row| {
                arrow_cast_f64(&list.value(row)).ok_or_else(|| TableError::WrongType {
                    path: self.path.clone(),
                    column: name.into(),
                    found: list.data_type().to_string(),
                    expected: "FixedSizeList<number>".into(),
                })
            })
            .collect()
    }

    fn no_nulls(&self, name: &str, column: &dyn Array) -> Result<(), TableError> {
        match (0..column.len()).find(|&row| column.is_null(row)) {
            Some(row) => Err(TableError::BadValue { path: self.path.clone(), column: name.into(), row, message: "null".into() }),
            None => Ok(()),
        }
    }
}

/// The `*.parquet` files of a directory of parts (see [`Table::read`]), in natural order of
/// their names.
pub fn parquet_parts(directory: &Path) -> Result<Vec<PathBuf>, TableError> {
    let io = |source| TableError::Io { path: directory.to_path_buf(), source };
    let mut parts: Vec<PathBuf> = std::fs::read_dir(directory)
        .map_err(io)?
        .map(|entry| entry.map(|e| e.path()))
        .collect::<Result<Vec<_>, _>>()
        .map_err(io)?
        .into_iter()
        .filter(|p| p.is_file() && p.extension().is_some_and(|e| e == "parquet"))
        .collect();
    parts.sort_by_cached_key(|p| {
        let name = p.to_string_lossy().into_owned();
        (natural_key(&name), name)
    });
    Ok(parts)
}

/// The values of a Utf8, LargeUtf8 or Utf8View array; None for any other type.
fn plain_strings(column: &dyn Array) -> Option<Vec<Option<String>>> {
    use arrow_array::cast::AsArray;
    let owned = |v: Option<&str>| v.map(String::from);
    column
        .as_string_opt::<i32>()
        .map(|a| a.iter().map(owned).collect())
        .or_else(|| column.as_string_opt::<i64>().map(|a| a.iter().map(owned).collect()))
        .or_else(|| column.as_string_view_opt().map(|a| a.iter().map(owned).collect()))
}

/// One Parquet file as read: its schema, record batches and footer metadata.
struct ParquetBatches {
    schema: arrow_schema::SchemaRef,
    batches: Vec<RecordBatch>,
    metadata: BTreeMap<String, String>,
}

fn read_parquet_batches(path: &Path) -> Result<ParquetBatches, TableError> {
    let file = File::open(path).map_err(|source| TableError::Io { path: path.to_path_buf(), source })?;
    if file.metadata().map_err(|source| TableError::Io { path: path.to_path_buf(), source })?.len() == 0 {
        return Err(TableError::Empty { path: path.to_path_buf(), expected: "a Parquet file" });
    }
    let parquet = |source| TableError::Parquet { path: path.to_path_buf(), source };
    let builder = ParquetRecordBatchReaderBuilder::try_new(file).map_err(parquet)?;
    let metadata = key_value_map(builder.metadata().file_metadata().key_value_metadata());
    let schema = builder.schema().clone();
    let reader = builder.build().map_err(parquet)?;
    let batches = reader.collect::<Result<_, _>>().map_err(|source| TableError::Arrow { path: path.to_path_buf(), source })?;
    Ok(ParquetBatches { schema, batches, metadata })
}

/// A name's sort key with each digit run as a fixed-width number ("part.2" before "part.10";
/// runs beyond 20 digits compare as text), so the keys compare as strings.
fn natural_key(name: &str) -> String {
    let mut key = String::new();
    let mut digits = String::new();
    for c in name.chars().chain(std::iter::once('\0')) {
        if c.is_ascii_digit() {
            digits.push(c);
            continue;
        }
        if !digits.is_empty() {
            key.push_str(&format!("{:0>20}", digits.trim_start_matches('0')));
            digits.clear();
        }
        key.push(c);
    }
    key
}

fn arrow_select_concat(schema: &arrow_schema::SchemaRef, batches: &[RecordBatch]) -> Result<RecordBatch, ArrowError> {
    if batches.len() == 1 {
        return Ok(batches[0].clone());
    }
    arrow_select::concat::concat_batches(schema, batches)
}

/// A list column's row lengths and the items its rows span.
fn list_values<O: arrow_array::OffsetSizeTrait>(list: &arrow_array::GenericListArray<O>) -> (Vec<usize>, ArrayRef) {
    let offsets = list.value_offsets();
    let lengths = offsets.windows(2).map(|w| (w[1] - w[0]).as_usize()).collect();
    let (first, last) = (offsets[0].as_usize(), offsets[list.len()].as_usize());
    (lengths, list.values().slice(first, last - first))
}

fn arrow_cast_f64(column: &ArrayRef) -> Option<Vec<f64>> {
    use arrow_array::cast::AsArray;
    use arrow_array::types::*;
    let values = match column.data_type() {
        DataType::Float64 => column.as_primitive::<Float64Type>().values().to_vec(),
        DataType::Float32 => column.as_primitive::<Float32Type>().values().iter().map(|&v| v as f64).collect(),
        DataType::Int64 => column.as_primitive::<Int64Type>().values().iter().map(|&v| v as f64).collect(),
        DataType::Int32 => column.as_primitive::<Int32Type>().values().iter().map(|&v| v as f64).collect(),
        DataType::Int16 => column.as_primitive::<Int16Type>().values().iter().map(|&v| v as f64).collect(),
        DataType::Int8 => column.as_primitive::<Int8Type>().values().iter().map(|&v| v as f64).collect(),
        DataType::UInt64 => column.as_primitive::<UInt64Type>().values().iter().map(|&v| v as f64).collect(),
        DataType::UInt32 => column.as_primitive::<UInt32Type>().values().iter().map(|&v| v as f64).collect(),
        DataType::UInt16 => column.as_primitive::<UInt16Type>().values().iter().map(|&v| v as f64).collect(),
        DataType::UInt8 => column.as_primitive::<UInt8Type>().values().iter().map(|&v| v as f64).collect(),
        _ => return None,
    };
    Some(values)
}

/// A `FixedSizeList<f32>` array of `width`-long rows from flat row-major values.
pub fn vector_array(width: usize, values: Vec<f32>) -> Result<FixedSizeListArray, ArrowError> {
    let item = Arc::new(Field::new("item", DataType::Float32, false));
    let width = i32::try_from(width).map_err(|_| ArrowError::InvalidArgumentError(format!("vector width {width} too large")))?;
    FixedSizeListArray::try_new(item, width, Arc::new(Float32Array::from(values)), None)
}

/// An f64 column.
pub fn f64_array(values: Vec<f64>) -> ArrayRef {
    Arc::new(Float64Array::from(values))
}

/// An in-memory table of nullable columns, for unit tests of the stages.
#[cfg(test)]
pub(crate) fn test_table(columns: Vec<(&str, ArrayRef)>) -> Table {
    let fields: Vec<Field> = columns.iter().map(|(name, array)| Field::new(*name, array.data_type().clone(), true)).collect();
    let batch = RecordBatch::try_new(Arc::new(arrow_schema::Schema::new(fields)), columns.into_iter().map(|(_, a)| a).collect()).expect("consistent columns");
    Table { path: "test".into(), batch, metadata: Default::default() }
}

#[cfg(test)]
mod tests {
    use super::*;
    use arrow_array::StringArray;
    use arrow_schema::Schema;

    fn sample() -> RecordBatch {
        let vectors = vector_array(3, vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]).unwrap();
        let schema = Schema::new(vec![
            Field::new("sim", DataType::Utf8, false),
            Field::new("x", DataType::Float64, false),
            Field::new("v", vectors.data_type().clone(), false),
        ]);
        RecordBatch::try_new(Arc::new(schema), vec![Arc::new(StringArray::from(vec!["a", "b"])), f64_array(vec![0.5, -1.0]), Arc::new(vectors)]).unwrap()
    }

    #[test]
    fn round_trip_with_metadata_and_identical_bytes() {
        let dir = tempfile::tempdir().unwrap();
        let meta = BTreeMap::from([(META_STAGE.to_string(), "test".to_string())]);
        let (a, b) = (dir.path().join("a.parquet"), dir.path().join("b.parquet"));
        write_parquet_atomically(&a, &sample(), &meta).unwrap();
        write_parquet_atomically(&b, &sample(), &meta).unwrap();
        assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
        let table = Table::read(&a).unwrap();
        assert_eq!(table.metadata.get(META_STAGE).map(String::as_str), Some("test"));
        assert_eq!(table.string_column("sim").unwrap(), ["a", "b"]);
        assert_eq!(table.f64_column("x").unwrap(), [0.5, -1.0]);
        assert_eq!(table.vector_column("v").unwrap(), (3, vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]));
    }

    #[test]
    fn errors_name_the_file_and_column() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.parquet");
        write_parquet(&path, &sample(), &BTreeMap::new()).unwrap();
        let table = Table::read(&path).unwrap();
        let missing = table.f64_column("y").unwrap_err().to_string();
        assert!(missing.contains("t.parquet") && missing.contains("`y` is missing") && missing.contains("sim, x, v"), "{missing}");
        let wrong = table.f64_column("sim").unwrap_err().to_string();
        assert!(wrong.contains("`sim` has type Utf8"), "{wrong}");
        let fraction = table.u64_column("x").unwrap_err().to_string();
        assert!(fraction.contains("row 0") && fraction.contains("0.5"), "{fraction}");
    }

    #[test]
    fn a_directory_of_parts_reads_in_natural_order_and_a_stray_schema_is_named() {
        let dir = tempfile::tempdir().unwrap();
        let parts = dir.path().join("points.parquet");
        std::fs::create_dir(&parts).unwrap();
        let rows = |names: Vec<&str>, x: Vec<f64>| {
            let schema = Schema::new(vec![Field::new("sim", DataType::Utf8, false), Field::new("x", DataType::Float64, false)]);
            RecordBatch::try_new(Arc::new(schema), vec![Arc::new(StringArray::from(names)), f64_array(x)]).unwrap()
        };
        // Written out of order; part.2 comes before part.10 (not as text), and other files are
        // not parts.
        write_parquet(&parts.join("part.10.parquet"), &rows(vec!["c"], vec![3.0]), &BTreeMap::new()).unwrap();
        write_parquet(&parts.join("part.2.parquet"), &rows(vec!["a", "b"], vec![1.0, 2.0]), &BTreeMap::new()).unwrap();
        std::fs::write(parts.join("_SUCCESS"), "").unwrap();
        let table = Table::read(&parts).unwrap();
        assert_eq!(table.string_column("sim").unwrap(), ["a", "b", "c"]);
        assert_eq!(table.f64_column("x").unwrap(), [1.0, 2.0, 3.0]);

        write_parquet(&parts.join("part.11.parquet"), &sample(), &BTreeMap::new()).unwrap();
        let error = Table::read(&parts).err().expect("a part with other columns").to_string();
        assert!(error.contains("part.11.parquet") && error.contains("its columns differ from the first part's"), "{error}");
    }

    #[test]
    fn a_categorical_text_column_reads_as_its_names_with_nulls_kept() {
        use arrow_array::{DictionaryArray, types::Int8Type};
        let types: DictionaryArray<Int8Type> = vec![Some("tumour"), None, Some("T cell"), Some("tumour")].into_iter().collect();
        let table = test_table(vec![("celltype", Arc::new(types) as ArrayRef), ("x", f64_array(vec![0.0; 4]))]);
        assert!(table.is_text_column("celltype").unwrap());
        assert!(!table.is_text_column("x").unwrap());
        let names = table.nullable_string_column("celltype").unwrap();
        assert_eq!(names, [Some("tumour".to_string()), None, Some("T cell".to_string()), Some("tumour".to_string())]);
    }

    #[test]
    fn csv_empty_cells_are_nulls_and_a_header_only_file_keeps_numeric_columns() {
        let path = Path::new("t.csv");
        let table = Table::parse_csv(path, b"sim,phase,x\ns0,iv,1\ns1,,\ns2, v ,2.5\n").unwrap();
        assert_eq!(table.nullable_string_column("phase").unwrap(), [Some("iv".to_string()), None, Some("v".to_string())]);
        assert_eq!(table.nullable_f64_column("x").unwrap(), [Some(1.0), None, Some(2.5)]);
        let message = table.f64_column("x").unwrap_err().to_string();
        assert_eq!(message, "t.csv: column `x`, row 1: null");
        let empty = Table::parse_csv(path, b"dim,birth,death\n").unwrap();
        assert_eq!((empty.num_rows(), empty.f64_column("birth").unwrap()), (0, vec![]));
    }
}
