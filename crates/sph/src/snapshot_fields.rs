//! The point arrays of a snapshot, chosen by `output.fields` (docs page `scene-files.md` §3):
//! one list for `sph run`'s `.vtu` files and for a distributed run's pieces and `.pvtu`.

use crate::build::BlockEnds;
use crate::spec::FieldName;
use crate::vtk::Array;
use sph_core::material::{SolidState, State, SwitchState};
use sph_core::{Particles, Vector};

/// Every field, in the order a snapshot holds them, with its VTK type and components.
const TABLE: [(FieldName, &str, &str, usize); 10] = [
    (FieldName::Id, "id", "Int64", 1),
    (FieldName::Block, "block", "Int64", 1),
    (FieldName::Rank, "rank", "Int64", 1),
    (FieldName::Velocity, "velocity", "Float64", 3),
    (FieldName::Speed, "speed", "Float64", 1),
    (FieldName::Density, "density", "Float64", 1),
    (FieldName::Pressure, "pressure", "Float64", 1),
    (FieldName::Energy, "energy", "Float64", 1),
    (FieldName::Mass, "mass", "Float64", 1),
    (FieldName::SmoothingLength, "smoothing_length", "Float64", 1),
];

/// What a run's snapshots hold: the chosen fields (all by default) in the table's order,
/// the blocks' ends (for `block`: particles are numbered block after block at the start,
/// and ids travel with them) and the rank (for `rank`; none outside a distributed run,
/// which then writes no rank).
///
/// [docs: scene-files.md §3](sph-docs:scene-files.html#3-output-what-paraview-opens).
#[derive(Clone, Debug, PartialEq)]
pub struct SnapshotFields {
    fields: Vec<FieldName>,
    /// The material state's fields chosen (`stress`, `alpha`), or all by default.
    state: Vec<FieldName>,
    /// Whether `energy` is chosen (or all are): written only where the scene integrates
    /// it ([`SnapshotFields::energy`]).
    energy: bool,
    ends: BlockEnds,
    rank: Option<usize>,
}

impl SnapshotFields {
    /// The fields `chosen` (`None`: all), for blocks of `counts` particles, on `rank`.
    pub fn new(chosen: Option<&[FieldName]>, counts: &[usize], rank: Option<usize>) -> Self {
        let fields = TABLE
            .iter()
            .map(|t| t.0)
            .filter(|f| chosen.is_none_or(|c| c.contains(f)))
            .filter(|f| *f != FieldName::Rank || rank.is_some())
            .filter(|f| *f != FieldName::Energy)
            .collect();
        let ends = BlockEnds::new(counts);
        let state = [FieldName::Stress, FieldName::Alpha]
            .into_iter()
            .filter(|f| chosen.is_none_or(|c| c.contains(f)))
            .collect();
        let energy = chosen.is_none_or(|c| c.contains(&FieldName::Energy));
        Self { fields, ends, rank, state, energy }
    }

    /// With the specific internal energy `energy`, if chosen, where the scene integrates it
    /// (a gas's; a liquid's and a solid's is not a field of theirs).
    pub fn energy(mut self, integrated: bool) -> Self {
        if integrated && self.energy && !self.fields.contains(&FieldName::Energy) {
            // In the table's order: after every chosen field that comes before it.
            let place = |f: &FieldName| TABLE.iter().position(|t| t.0 == *f);
            let at = self.fields.iter().filter(|f| place(f) < place(&FieldName::Energy)).count();
            self.fields.insert(at, FieldName::Energy);
        }
        self
    }

    /// The point arrays of the fluid of `p`.
    pub fn arrays<V: Vector>(&self, p: &Particles<V>) -> Vec<Array<'static>> {
        let n = p.n_fluid();
        let c3 = |v: V| -> [f64; 3] { core::array::from_fn(|a| if a < V::DIM { v.get(a) } else { 0.0 }) };
        let block = |id: u64| self.ends.block_of(id) as i64;
        self.fields
            .iter()
            .filter_map(|f| {
                Some(match f {
                    FieldName::Id => Array::I64("id", p.id[..n].iter().map(|&i| i as i64).collect()),
                    FieldName::Block => Array::I64("block", p.id[..n].iter().map(|&i| block(i)).collect()),
                    FieldName::Rank => Array::I64("rank", vec![self.rank.unwrap_or(0) as i64; n]),
                    FieldName::Velocity => Array::Vec3("velocity", p.v[..n].iter().map(|&v| c3(v)).collect()),
                    FieldName::Speed => Array::F64("speed", p.v[..n].iter().map(|v| v.norm()).collect()),
                    FieldName::Density => Array::F64("density", p.rho[..n].to_vec()),
                    FieldName::Pressure => Array::F64("pressure", p.p[..n].to_vec()),
                    FieldName::Energy => Array::F64("energy", p.u[..n].to_vec()),
                    FieldName::Mass => Array::F64("mass", p.m[..n].to_vec()),
                    FieldName::SmoothingLength => Array::F64("smoothing_length", p.h[..n].to_vec()),
                    // The material's arrays ([`SnapshotFields::state_arrays`]).
                    FieldName::Stress | FieldName::Alpha => return None,
                })
            })
            .collect()
    }

    /// The material state's arrays, where its field is chosen (`stress`: a solid's; `alpha`:
    /// a switch's; nothing for a fluid's `()`).
    pub fn state_arrays<V: Vector, S: StateArrays<V>>(&self, state: &[S]) -> Vec<Array<'static>> {
        if self.state.contains(&S::FIELD) { S::arrays(state) } else { Vec::new() }
    }

    /// Writes the fluid of `p` with these arrays, and its material's `state` (one record a
    /// fluid particle, or none), as a `.vtu` at `path`.
    pub fn write<V: Vector, S: StateArrays<V>>(
        &self,
        path: &std::path::Path,
        p: &Particles<V>,
        state: &[S],
    ) -> std::io::Result<()> {
        let c3 = |v: V| -> [f64; 3] { core::array::from_fn(|a| if a < V::DIM { v.get(a) } else { 0.0 }) };
        let points: Vec<[f64; 3]> = p.x[..p.n_fluid()].iter().map(|&x| c3(x)).collect();
        let mut arrays = self.arrays(p);
        arrays.extend(self.state_arrays(state));
        crate::vtk::particles(path, &points, &arrays)
    }

    /// The arrays' names, VTK types and components (what a `.pvtu` lists).
    pub fn header(&self) -> Vec<(&'static str, &'static str, usize)> {
        TABLE.iter().filter(|t| self.fields.contains(&t.0)).map(|t| (t.1, t.2, t.3)).collect()
    }

    /// The same fields on another rank.
    pub fn on_rank(&self, rank: usize) -> Self {
        Self { rank: Some(rank), ..self.clone() }
    }
}

/// A material state's point arrays in a snapshot: none for a fluid, a solid's deviatoric
/// stress components, von Mises stress and plastic strain, a viscosity switch's α.
///
/// [docs: scene-files.md §3](sph-docs:scene-files.html#3-output-what-paraview-opens).
pub trait StateArrays<V: Vector>: State<V> {
    /// The `output.fields` name that chooses them.
    const FIELD: FieldName;
    /// The arrays of `state` (one record a particle).
    fn arrays(state: &[Self]) -> Vec<Array<'static>>;
}

impl<V: Vector> StateArrays<V> for () {
    const FIELD: FieldName = FieldName::Stress;
    fn arrays(_state: &[Self]) -> Vec<Array<'static>> {
        Vec::new()
    }
}

impl<V: Vector> StateArrays<V> for SolidState<V> {
    const FIELD: FieldName = FieldName::Stress;
    fn arrays(state: &[Self]) -> Vec<Array<'static>> {
        let fields = <Self as State<V>>::FIELDS;
        let mut out: Vec<Array<'static>> = fields
            .iter()
            .enumerate()
            .map(|(k, name)| Array::F64(name, state.iter().map(|s| s.component(k)).collect()))
            .collect();
        out.push(Array::F64("von_mises", state.iter().map(|s| s.equivalent_stress()).collect()));
        out
    }
}

impl<V: Vector> StateArrays<V> for SwitchState {
    const FIELD: FieldName = FieldName::Alpha;
    fn arrays(state: &[Self]) -> Vec<Array<'static>> {
        vec![Array::F64("alpha", state.iter().map(|s| s.alpha).collect())]
    }
}
