//! Parallel VTK: each rank writes its own particles (`particles_K_rR.vtu`), rank 0 the
//! `.pvtu` that names the pieces and the `.pvd` collection of every output time, which is
//! what ParaView opens.

use crate::comm::Comm;
use crate::distributed::{DistError, agree};
use sph::snapshot_fields::SnapshotFields;
use sph::vtk;
use sph_core::{Particles, Vector};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A run's parallel VTK output in a folder.
///
/// Explained in [docs: distributed.md §6](sph-docs:distributed.html#6-running-on-a-cluster).
#[derive(Debug)]
pub struct ParallelVtk {
    dir: PathBuf,
    name: String,
    /// The pieces' point arrays (the scene's `output.fields`; the rank's own added).
    fields: SnapshotFields,
    entries: Vec<(f64, String, usize)>,
    frames: usize,
}

/// The walls of a snapshot: lines (2D) and polygons (3D), as `sph::vtk::walls` takes them.
///
/// Explained in [docs: distributed.md §6](sph-docs:distributed.html#6-running-on-a-cluster).
pub type Walls = sph::build::PlacedOutlines;

impl ParallelVtk {
    /// Output named `name` (the `.pvd`'s stem) in `dir`, which rank 0 creates, its pieces
    /// holding `fields` (with this rank's). Collective.
    pub fn create<C: Comm + ?Sized>(
        comm: &C,
        dir: &Path,
        name: &str,
        fields: &SnapshotFields,
    ) -> Result<Self, DistError> {
        let made = if comm.rank() == 0 { std::fs::create_dir_all(dir) } else { Ok(()) };
        agree(comm, made.map_err(|e| format!("{}: {e}", dir.display())))?;
        let fields = fields.on_rank(comm.rank());
        Ok(Self { dir: dir.to_path_buf(), name: name.to_string(), fields, entries: Vec::new(), frames: 0 })
    }

    /// The output in `dir` of a run resumed after `frames` snapshots: the `.pvd` keeps the
    /// entries of those (the next snapshot is `frames`, written over any later one of the
    /// interrupted run). Collective.
    pub fn resume<C: Comm + ?Sized>(
        comm: &C,
        dir: &Path,
        name: &str,
        frames: u64,
        fields: &SnapshotFields,
    ) -> Result<Self, DistError> {
        let collection = dir.join(format!("{name}.pvd"));
        let read = if comm.rank() == 0 { vtk::read_collection(&collection) } else { Ok(Vec::new()) };
        let mut entries = agree(comm, read)?;
        // A snapshot's files end in its index: `particles_00003.pvtu`, `walls_00003.vtp`.
        let index = |file: &str| file.rsplit('_').next()?.split('.').next()?.parse::<u64>().ok();
        entries.retain(|(_, file, _)| index(file).is_some_and(|k| k < frames));
        let listed = entries.iter().filter(|e| e.1.ends_with(".pvtu")).count() as u64;
        let complete = comm.rank() != 0 || listed == frames;
        let complete = complete.then_some(()).ok_or_else(|| {
            format!("{}: lists {listed} snapshots, the checkpoint follows {frames}", collection.display())
        });
        agree(comm, complete)?;
        let fields = fields.on_rank(comm.rank());
        Ok(Self { dir: dir.to_path_buf(), name: name.to_string(), fields, entries, frames: frames as usize })
    }

    /// Writes this rank's fluid at `time` as piece `rank` of the next snapshot; once every
    /// rank has written its piece, rank 0 writes the `.pvtu` and the `.pvd` (so a run that
    /// fails later leaves every snapshot it listed readable). Collective.
    ///
    /// `walls`: the walls' lines and polygons at `time` (see `sph::build::placed_outlines`),
    /// which rank 0 writes beside (`walls_K.vtp`, part 1 of the collection).
    pub fn snapshot<C: Comm + ?Sized, V: Vector>(
        &mut self,
        comm: &C,
        p: &Particles<V>,
        time: f64,
        walls: Option<&Walls>,
    ) -> Result<(), DistError> {
        let (k, rank) = (self.frames, comm.rank());
        let piece = |r: usize| format!("particles_{k:05}_r{r}.vtu");
        let path = self.dir.join(piece(rank));
        let written = self.fields.write::<V, ()>(&path, p, &[]);
        agree(comm, written.map_err(|e| format!("{}: {e}", path.display())))?;
        self.frames += 1;
        let index = if rank == 0 {
            let pvtu = format!("particles_{k:05}.pvtu");
            self.entries.push((time, pvtu.clone(), 0));
            let vtp = format!("walls_{k:05}.vtp");
            let walls = walls.map_or(Ok(()), |(lines, polys)| {
                self.entries.push((time, vtp.clone(), 1));
                vtk::walls(&self.dir.join(&vtp), lines, polys)
            });
            let pieces: Vec<String> = (0..comm.size()).map(piece).collect();
            let collection = self.dir.join(format!("{}.pvd", self.name));
            walls
                .and_then(|()| vtk::write_atomic(&self.dir.join(&pvtu), pvtu_text(&pieces, &self.fields).as_bytes()))
                .and_then(|()| vtk::collection(&collection, &self.entries))
                .map_err(|e| format!("{}: {e}", self.dir.display()))
        } else {
            Ok(())
        };
        agree(comm, index)
    }
}

/// The `.pvtu` naming `pieces`, with the arrays every piece holds.
fn pvtu_text(pieces: &[String], fields: &SnapshotFields) -> String {
    let mut x = String::from("<?xml version=\"1.0\"?>\n");
    x.push_str(
        "<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n",
    );
    x.push_str("<PUnstructuredGrid GhostLevel=\"0\">\n<PPointData>\n");
    for (name, ty, comps) in fields.header() {
        let _ = writeln!(x, "<PDataArray type=\"{ty}\" Name=\"{name}\" NumberOfComponents=\"{comps}\"/>");
    }
    x.push_str("</PPointData>\n<PPoints>\n<PDataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\"/>\n</PPoints>\n");
    for piece in pieces {
        let _ = writeln!(x, "<Piece Source=\"{piece}\"/>");
    }
    x.push_str("</PUnstructuredGrid>\n</VTKFile>\n");
    x
}
