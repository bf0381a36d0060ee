//! Append-only CSV streams (`thermo.csv`, `tether.csv`, `probe.csv`): a `#` comment header
//! with the parameters, a column header line, then rows. On resume the file is cut back to
//! the length recorded in the checkpoint, so rows are neither duplicated nor lost.

use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

/// An append-only CSV file.
pub struct CsvStream {
    path: PathBuf,
    out: BufWriter<File>,
    len: u64,
}

impl CsvStream {
    /// Create (truncate) a stream with its comment lines and column names.
    pub fn create(
        path: &Path,
        comments: &[String],
        columns: &[&str],
    ) -> std::io::Result<CsvStream> {
        let f = File::create(path)?;
        let mut s = CsvStream {
            path: path.to_path_buf(),
            out: BufWriter::new(f),
            len: 0,
        };
        let mut head = String::new();
        for c in comments {
            head += &format!("# {c}\n");
        }
        head += &columns.join(",");
        head += "\n";
        s.write_raw(head.as_bytes())?;
        Ok(s)
    }

    /// Create (truncate) a stream without any header (e.g. a LAMMPS dump).
    pub fn create_raw(path: &Path) -> std::io::Result<CsvStream> {
        let f = File::create(path)?;
        Ok(CsvStream {
            path: path.to_path_buf(),
            out: BufWriter::new(f),
            len: 0,
        })
    }

    /// Append raw text.
    pub fn text(&mut self, s: &str) -> std::io::Result<()> {
        self.write_raw(s.as_bytes())
    }

    /// Reopen a stream for appending after cutting it to `len` bytes (resume).
    pub fn resume(path: &Path, len: u64) -> std::io::Result<CsvStream> {
        let mut f = OpenOptions::new().read(true).write(true).open(path)?;
        f.set_len(len)?;
        f.seek(SeekFrom::Start(len))?;
        Ok(CsvStream {
            path: path.to_path_buf(),
            out: BufWriter::new(f),
            len,
        })
    }

    fn write_raw(&mut self, b: &[u8]) -> std::io::Result<()> {
        self.out.write_all(b)?;
        self.len += b.len() as u64;
        Ok(())
    }

    /// Append one row of pre-formatted fields.
    pub fn row(&mut self, fields: &[String]) -> std::io::Result<()> {
        let mut line = fields.join(",");
        line.push('\n');
        self.write_raw(line.as_bytes())
    }

    /// Flush to the OS and to disk; returns the byte length (what a checkpoint records).
    pub fn sync(&mut self) -> std::io::Result<u64> {
        self.out.flush()?;
        self.out.get_ref().sync_data()?;
        Ok(self.len)
    }

    pub fn len(&self) -> u64 {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// Format a float with `sig` significant digits in scientific notation.
pub fn g(v: f64, sig: usize) -> String {
    format!("{:.*e}", sig.saturating_sub(1), v)
}
