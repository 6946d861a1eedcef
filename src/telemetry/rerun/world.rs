//! The world besides the vehicle in a recording: bodies and obstacles drawn from their shapes
//! (logged once, moved by their transforms), attachments as line strips coloured by tension
//! (grey and thin while slack), and swing and tension plots per attachment.

use super::columns::{send_at, Poses, ScalarColumn};
use super::{f3, quat};
use crate::telemetry::{paths, WorldRecord};
use crate::world::{ShapeSpec, WorldLayout};
use ::rerun::{
    Boxes3D, Capsules3D, Color, Cylinders3D, Ellipsoids3D, EntityPath, FillMode, LineStrip3D,
    LineStrips3D, RecordingStream, RecordingStreamResult, Rgba32, SeriesLines, TimelineName,
    Transform3D,
};
use nalgebra::Vector3;

const BODY: Color = Color(Rgba32::from_unmultiplied_rgba(230, 150, 40, 255));
const OBSTACLE: Color = Color(Rgba32::from_unmultiplied_rgba(150, 150, 160, 200));
const SLACK: Color = Color(Rgba32::from_unmultiplied_rgba(160, 160, 160, 255));

/// The world's entities, resolved once, and what has been recorded for them since the last
/// [`WorldScene::send`].
pub(super) struct WorldScene {
    bodies: Vec<(EntityPath, Poses)>,
    /// The moving obstacles, by their index among the scenario's obstacles (the others are
    /// posed once, statically: a static pose would hide every pose logged over time).
    moving_obstacles: Vec<(usize, EntityPath, Poses)>,
    attachments: Vec<Attachment>,
    /// Joint position series of an articulated vehicle.
    joints: Vec<(EntityPath, ScalarColumn)>,
    /// Tension drawn fully red, N (twice the hanging weight of the heaviest body).
    full_scale_n: f64,
}

/// A cable: its line (redrawn every record), swing and tension plots.
struct Attachment {
    line: EntityPath,
    swing: EntityPath,
    tension: EntityPath,
    times: Vec<f64>,
    strips: Vec<LineStrip3D>,
    colors: Vec<Color>,
    radii: Vec<f32>,
    swings: ScalarColumn,
    tensions: ScalarColumn,
    /// Whether the last record found it released (its line is cleared once, then nothing is
    /// logged for it while it stays so).
    released: bool,
}

impl Attachment {
    fn send(&mut self, rec: &RecordingStream, timeline: TimelineName) -> RecordingStreamResult<()> {
        self.swings.send(rec, &self.swing, timeline)?;
        self.tensions.send(rec, &self.tension, timeline)?;
        send_at(rec, &self.line, timeline, &mut self.times, || {
            LineStrips3D::update_fields()
                .with_strips(self.strips.drain(..))
                .with_colors(self.colors.drain(..))
                .with_radii(self.radii.drain(..))
                .columns_of_unit_batches()
        })
    }
}

/// One shape as a rerun archetype at its entity's origin.
fn log_shape(
    rec: &RecordingStream,
    path: &EntityPath,
    shape: &ShapeSpec,
    color: Color,
) -> RecordingStreamResult<()> {
    match *shape {
        ShapeSpec::Box { size_m } => rec.log_static(
            path.clone(),
            &Boxes3D::from_centers_and_sizes([[0.0f32; 3]], [f3(&size_m.into())])
                .with_fill_mode(FillMode::Solid)
                .with_colors([color]),
        ),
        ShapeSpec::Sphere { radius_m } => rec.log_static(
            path.clone(),
            &Ellipsoids3D::from_centers_and_radii([[0.0f32; 3]], [radius_m as f32])
                .with_fill_mode(FillMode::Solid)
                .with_colors([color]),
        ),
        ShapeSpec::Cylinder { radius_m, length_m } => rec.log_static(
            path.clone(),
            &Cylinders3D::from_lengths_and_radii([length_m as f32], [radius_m as f32])
                .with_fill_mode(FillMode::Solid)
                .with_colors([color]),
        ),
        ShapeSpec::Capsule { radius_m, length_m } => rec.log_static(
            path.clone(),
            &Capsules3D::from_lengths_and_radii([length_m as f32], [radius_m as f32])
                .with_translations([[0.0, 0.0, -(length_m as f32) / 2.0]])
                .with_fill_mode(FillMode::Solid)
                .with_colors([color]),
        ),
        ShapeSpec::Plane { normal } => {
            // A 20 m square tile, turned from +z onto the normal.
            let n = Vector3::from(normal).normalize();
            let q = nalgebra::UnitQuaternion::rotation_between(&Vector3::z(), &n)
                .unwrap_or_else(nalgebra::UnitQuaternion::identity);
            rec.log_static(
                path.clone(),
                &Boxes3D::from_centers_and_sizes([[0.0f32; 3]], [[20.0f32, 20.0, 0.002]])
                    .with_quaternions([quat(&q)])
                    .with_fill_mode(FillMode::Solid)
                    .with_colors([color]),
            )
        }
    }
}

impl WorldScene {
    /// Logs every static shape, the static obstacles' poses and the plot styles.
    pub(super) fn begin(
        rec: &RecordingStream,
        layout: &WorldLayout,
        gravity: f64,
    ) -> RecordingStreamResult<WorldScene> {
        let mut bodies = Vec::new();
        for b in &layout.bodies {
            let path = EntityPath::from(paths::body(&b.name));
            log_shape(rec, &path, &b.shape, BODY)?;
            bodies.push((path, Poses::default()));
        }
        let mut moving_obstacles = Vec::new();
        for (k, o) in layout.obstacles.iter().enumerate() {
            let path = EntityPath::from(paths::obstacle(&o.name));
            log_shape(rec, &path, &o.shape, OBSTACLE)?;
            if o.motion.is_some() {
                moving_obstacles.push((k, path, Poses::default()));
                continue;
            }
            let pose = nalgebra::UnitQuaternion::from_euler_angles(
                o.attitude[0],
                o.attitude[1],
                o.attitude[2],
            );
            rec.log_static(
                path,
                &Transform3D::from_translation_rotation(f3(&o.position.into()), quat(&pose)),
            )?;
        }
        let mut attachments = Vec::new();
        for a in &layout.attachments {
            let (swing, tension) = (
                EntityPath::from(paths::swing(&a.name)),
                EntityPath::from(paths::tension(&a.name)),
            );
            for plot in [&swing, &tension] {
                rec.log_static(
                    plot.clone(),
                    &SeriesLines::new().with_names([a.name.clone()]),
                )?;
            }
            attachments.push(Attachment {
                line: EntityPath::from(paths::attachment(&a.name)),
                swing,
                tension,
                times: Vec::new(),
                strips: Vec::new(),
                colors: Vec::new(),
                radii: Vec::new(),
                swings: ScalarColumn::default(),
                tensions: ScalarColumn::default(),
                released: false,
            });
        }
        let mut joints = Vec::new();
        for j in &layout.joints {
            let path = EntityPath::from(paths::joint(j));
            rec.log_static(path.clone(), &SeriesLines::new().with_names([j.clone()]))?;
            joints.push((path, ScalarColumn::default()));
        }
        let heaviest = layout.bodies.iter().map(|b| b.mass_kg).fold(0.0, f64::max);
        Ok(WorldScene {
            bodies,
            moving_obstacles,
            attachments,
            joints,
            full_scale_n: (2.0 * heaviest * gravity).max(1e-3),
        })
    }

    /// Buffers the bodies' and moving obstacles' poses, the cables and their swing and
    /// tension, the joints' positions. A cable that is released is cleared at once (the
    /// timeline is at this record's time).
    pub(super) fn record(
        &mut self,
        rec: &RecordingStream,
        r: &WorldRecord<'_>,
    ) -> RecordingStreamResult<()> {
        for ((_, poses), b) in self.bodies.iter_mut().zip(r.bodies) {
            poses.push(r.t, &b.p_w, &b.q_wb);
        }
        for (k, _, poses) in &mut self.moving_obstacles {
            if let Some((p, q)) = r.obstacles.get(*k) {
                poses.push(r.t, p, q);
            }
        }
        for (cable, a) in self.attachments.iter_mut().zip(r.attachments) {
            if a.released {
                if !cable.released {
                    rec.log(cable.line.clone(), &::rerun::Clear::flat())?;
                }
                cable.released = true;
                continue;
            }
            cable.released = false;
            let (color, radius) = if a.taut {
                let s = (a.tension_n / self.full_scale_n).clamp(0.0, 1.0);
                let c = Rgba32::from_unmultiplied_rgba(
                    (60.0 + 195.0 * s) as u8,
                    (200.0 * (1.0 - s)) as u8,
                    60,
                    255,
                );
                (Color(c), 0.006)
            } else {
                (SLACK, 0.002)
            };
            cable.times.push(r.t);
            cable
                .strips
                .push(LineStrip3D::from_iter([f3(&a.from_w), f3(&a.to_w)]));
            cable.colors.push(color);
            cable.radii.push(radius);
            cable.swings.push(r.t, a.swing_rad);
            cable.tensions.push(r.t, a.tension_n);
        }
        for ((_, positions), j) in self.joints.iter_mut().zip(r.joints) {
            positions.push(r.t, j.position);
        }
        Ok(())
    }

    /// Sends everything buffered, one column chunk per entity.
    pub(super) fn send(
        &mut self,
        rec: &RecordingStream,
        timeline: TimelineName,
    ) -> RecordingStreamResult<()> {
        for (path, poses) in &mut self.bodies {
            poses.send(rec, path, timeline)?;
        }
        for (_, path, poses) in &mut self.moving_obstacles {
            poses.send(rec, path, timeline)?;
        }
        for cable in &mut self.attachments {
            cable.send(rec, timeline)?;
        }
        for (path, positions) in &mut self.joints {
            positions.send(rec, path, timeline)?;
        }
        Ok(())
    }
}
