//! Writes one zip archive (.fmu, .ssp), byte-identical for identical inputs.

use std::io::Write;
use std::path::Path;

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

/// Entries in the order they are written: (path inside the archive, content).
pub fn write_zip(path: &Path, entries: &[(String, Vec<u8>)]) -> Result<(), String> {
    let mut buf = std::io::Cursor::new(Vec::new());
    {
        let mut zip = ZipWriter::new(&mut buf);
        let opts = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .last_modified_time(DateTime::default())
            .unix_permissions(0o644);
        for (name, data) in entries {
            zip.start_file(name.as_str(), opts)
                .map_err(|e| format!("{}: cannot add {name}: {e}", path.display()))?;
            zip.write_all(data)
                .map_err(|e| format!("{}: cannot write {name}: {e}", path.display()))?;
        }
        zip.finish()
            .map_err(|e| format!("{}: cannot finish the archive: {e}", path.display()))?;
    }
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    std::fs::write(path, buf.into_inner()).map_err(|e| format!("cannot write {}: {e}", path.display()))
}
