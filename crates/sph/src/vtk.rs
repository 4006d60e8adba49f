//! VTK XML files ParaView opens: the particles as an `UnstructuredGrid` (`.vtu`, one vertex
//! cell per particle, every field a point array, binary appended data), the walls as
//! `PolyData` (`.vtp`, lines in 2D, polygons in 3D), and a `.pvd` collection with the times.
//!
//! A small writer rather than the `vtkio` crate: the three formats are a few dozen lines of
//! XML around raw little-endian arrays, `vtkio` would add a dependency tree and a reader we do
//! not need, and what ParaView reads is checked by VTK's own reader in CI (`.ci/run`, the
//! Python `vtk` package), so compatibility is proven either way. Every file is written to a
//! temporary name and renamed, so a reader (or a crash) never sees half a file.

use std::io::Write;
use std::path::Path;

/// A point array.
///
/// [docs: scene-files.md §3](sph-docs:scene-files.html#3-output-what-paraview-opens).
pub enum Array<'a> {
    /// Scalars.
    F64(&'a str, Vec<f64>),
    /// 3-component vectors.
    Vec3(&'a str, Vec<[f64; 3]>),
    /// Integers.
    I64(&'a str, Vec<i64>),
}

impl Array<'_> {
    fn name(&self) -> &str {
        match self {
            Array::F64(n, _) | Array::Vec3(n, _) | Array::I64(n, _) => n,
        }
    }
    fn header(&self, offset: usize) -> String {
        let (ty, comps) = match self {
            Array::F64(..) => ("Float64", 1),
            Array::Vec3(..) => ("Float64", 3),
            Array::I64(..) => ("Int64", 1),
        };
        format!(
            r#"<DataArray type="{ty}" Name="{}" NumberOfComponents="{comps}" format="appended" offset="{offset}"/>"#,
            self.name()
        )
    }
    fn bytes(&self) -> Vec<u8> {
        match self {
            Array::F64(_, v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            Array::Vec3(_, v) => v.iter().flatten().flat_map(|x| x.to_le_bytes()).collect(),
            Array::I64(_, v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
        }
    }
}

/// Writes `bytes` to `path` through a temporary file and a rename.
///
/// [docs: scene-files.md §3](sph-docs:scene-files.html#3-output-what-paraview-opens).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let tmp = path.with_extension(format!("{}.tmp", path.extension().and_then(|e| e.to_str()).unwrap_or("")));
    {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
    }
    std::fs::rename(&tmp, path)
}

/// The appended section: every array's bytes after its UInt64 byte count.
fn appended(arrays: &[&Array<'_>]) -> (Vec<usize>, Vec<u8>) {
    let mut offsets = Vec::new();
    let mut data = Vec::new();
    for a in arrays {
        offsets.push(data.len());
        let b = a.bytes();
        data.extend((b.len() as u64).to_le_bytes());
        data.extend(b);
    }
    (offsets, data)
}

/// The particles `points` with the point arrays `fields`, as an UnstructuredGrid of vertices.
///
/// [docs: scene-files.md §3](sph-docs:scene-files.html#3-output-what-paraview-opens).
pub fn particles(path: &Path, points: &[[f64; 3]], fields: &[Array<'_>]) -> std::io::Result<()> {
    let n = points.len();
    let pts = Array::Vec3("Points", points.to_vec());
    let conn = Array::I64("connectivity", (0..n as i64).collect());
    let offs = Array::I64("offsets", (1..=n as i64).collect());
    // VTK_VERTEX = 1, one byte a cell.
    let types: Vec<u8> = vec![1; n];
    let mut all: Vec<&Array<'_>> = vec![&pts, &conn, &offs];
    all.extend(fields);
    let (mut offsets, mut data) = appended(&all);
    offsets.push(data.len());
    data.extend((types.len() as u64).to_le_bytes());
    data.extend(&types);
    let mut x = String::new();
    x.push_str(r#"<?xml version="1.0"?>"#);
    x.push('\n');
    x.push_str(r#"<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64">"#);
    x.push_str(&format!("\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">\n<PointData>\n"));
    for (a, off) in fields.iter().zip(&offsets[3..]) {
        x.push_str(&a.header(*off));
        x.push('\n');
    }
    x.push_str("</PointData>\n<Points>\n");
    x.push_str(&pts.header(offsets[0]));
    x.push_str("\n</Points>\n<Cells>\n");
    x.push_str(&conn.header(offsets[1]));
    x.push('\n');
    x.push_str(&offs.header(offsets[2]));
    x.push('\n');
    x.push_str(&format!(
        r#"<DataArray type="UInt8" Name="types" NumberOfComponents="1" format="appended" offset="{}"/>"#,
        offsets[offsets.len() - 1]
    ));
    x.push_str("\n</Cells>\n</Piece>\n</UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_");
    let mut bytes = x.into_bytes();
    bytes.extend(data);
    bytes.extend(b"\n</AppendedData>\n</VTKFile>\n");
    write_atomic(path, &bytes)
}

/// Lines (2D walls) and polygons (3D faces) as PolyData.
///
/// [docs: scene-files.md §3](sph-docs:scene-files.html#3-output-what-paraview-opens).
pub fn walls(path: &Path, lines: &[Vec<[f64; 3]>], polys: &[Vec<[f64; 3]>]) -> std::io::Result<()> {
    let mut points = Vec::new();
    let mut cells = |groups: &[Vec<[f64; 3]>]| {
        let (mut conn, mut offs) = (Vec::new(), Vec::new());
        for g in groups {
            for p in g {
                conn.push(points.len() as i64);
                points.push(*p);
            }
            offs.push(conn.len() as i64);
        }
        (conn, offs)
    };
    let (lc, lo) = cells(lines);
    let (pc, po) = cells(polys);
    let pts = Array::Vec3("Points", points.clone());
    let arrays = [
        pts,
        Array::I64("connectivity", lc),
        Array::I64("offsets", lo),
        Array::I64("connectivity", pc),
        Array::I64("offsets", po),
    ];
    let refs: Vec<&Array<'_>> = arrays.iter().collect();
    let (offsets, data) = appended(&refs);
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\"?>\n");
    x.push_str(r#"<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" header_type="UInt64">"#);
    x.push_str(&format!(
        "\n<PolyData>\n<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"{}\" NumberOfStrips=\"0\" NumberOfPolys=\"{}\">\n",
        points.len(),
        lines.len(),
        polys.len()
    ));
    x.push_str(&format!("<Points>\n{}\n</Points>\n", arrays[0].header(offsets[0])));
    x.push_str(&format!("<Lines>\n{}\n{}\n</Lines>\n", arrays[1].header(offsets[1]), arrays[2].header(offsets[2])));
    x.push_str(&format!("<Polys>\n{}\n{}\n</Polys>\n", arrays[3].header(offsets[3]), arrays[4].header(offsets[4])));
    x.push_str("</Piece>\n</PolyData>\n<AppendedData encoding=\"raw\">\n_");
    let mut bytes = x.into_bytes();
    bytes.extend(data);
    bytes.extend(b"\n</AppendedData>\n</VTKFile>\n");
    write_atomic(path, &bytes)
}

/// A `.pvd` collection: `(time, file, part)` entries (part 0 the particles, 1 the walls).
///
/// [docs: scene-files.md §3](sph-docs:scene-files.html#3-output-what-paraview-opens).
pub fn collection(path: &Path, entries: &[(f64, String, usize)]) -> std::io::Result<()> {
    let mut x = String::from("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n");
    for (t, file, part) in entries {
        x.push_str(&format!("<DataSet timestep=\"{t:e}\" part=\"{part}\" file=\"{file}\"/>\n"));
    }
    x.push_str("</Collection>\n</VTKFile>\n");
    write_atomic(path, x.as_bytes())
}

/// The value of attribute `name` in the XML `tag` text.
fn attr(tag: &str, name: &str) -> Option<String> {
    let k = tag.find(&format!("{name}=\""))? + name.len() + 2;
    Some(tag[k..k + tag[k..].find('"')?].to_string())
}

/// Reads back what [`collection`] wrote: its `(time, file, part)` entries.
///
/// [docs: scene-files.md §3](sph-docs:scene-files.html#3-output-what-paraview-opens).
pub fn read_collection(path: &Path) -> Result<Vec<(f64, String, usize)>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut out = Vec::new();
    for tag in text.split("<DataSet").skip(1) {
        let bad = || format!("{}: a DataSet without timestep, part or file", path.display());
        let t = attr(tag, "timestep").and_then(|v| v.parse().ok()).ok_or_else(bad)?;
        let part = attr(tag, "part").and_then(|v| v.parse().ok()).ok_or_else(bad)?;
        out.push((t, attr(tag, "file").ok_or_else(bad)?, part));
    }
    Ok(out)
}

/// Named arrays read back: name, components, the flat values.
///
/// [docs: scene-files.md §3](sph-docs:scene-files.html#3-output-what-paraview-opens).
pub type Arrays = Vec<(String, usize, Vec<f64>)>;

/// Reads back what [`particles`] wrote, for the tests: the points and the named arrays
/// (each as flat f64 values), parsed from the XML header and the appended bytes.
///
/// [docs: scene-files.md §3](sph-docs:scene-files.html#3-output-what-paraview-opens).
pub fn read_particles(path: &Path) -> Result<(usize, Arrays), String> {
    let bytes = std::fs::read(path).map_err(|e| e.to_string())?;
    let marker = b"<AppendedData encoding=\"raw\">\n_";
    let at = bytes.windows(marker.len()).position(|w| w == marker).ok_or("no appended data")?;
    let head = std::str::from_utf8(&bytes[..at]).map_err(|e| e.to_string())?;
    let data = &bytes[at + marker.len()..];
    let n: usize = attr(head, "NumberOfPoints").and_then(|v| v.parse().ok()).ok_or("no NumberOfPoints")?;
    let mut out = Vec::new();
    for tag in head.split("<DataArray").skip(1) {
        let (name, ty) = (attr(tag, "Name").ok_or("no Name")?, attr(tag, "type").ok_or("no type")?);
        let comps: usize = attr(tag, "NumberOfComponents").and_then(|v| v.parse().ok()).unwrap_or(1);
        let off: usize = attr(tag, "offset").and_then(|v| v.parse().ok()).ok_or("no offset")?;
        let len =
            u64::from_le_bytes(data.get(off..off + 8).and_then(|b| b.try_into().ok()).ok_or("short header")?) as usize;
        let raw = data.get(off + 8..off + 8 + len).ok_or("short array")?;
        let values: Vec<f64> = match ty.as_str() {
            "Float64" => raw.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8]))).collect(),
            "Int64" => raw.chunks_exact(8).map(|c| i64::from_le_bytes(c.try_into().unwrap_or([0; 8])) as f64).collect(),
            "UInt8" => raw.iter().map(|&b| f64::from(b)).collect(),
            other => return Err(format!("unknown type {other}")),
        };
        out.push((name, comps, values));
    }
    Ok((n, out))
}
