//! The geometry a pass draws: the uploaded mesh's buffers, and the draw call for either the
//! analytic spheres (instanced quads) or the mesh.

use super::sphere::QUAD_VERTICES;

#[derive(Clone)]
pub(super) struct GpuMesh {
    pub(super) vertices: wgpu::Buffer,
    pub(super) indices: wgpu::Buffer,
    pub(super) count: u32,
}

/// The analytic spheres (all, or `only` one of them: `Some(None)` draws none) or the mesh.
pub(super) fn draw_geometry(
    pass: &mut wgpu::RenderPass<'_>,
    instances: Option<&(wgpu::Buffer, u32)>,
    mesh: Option<&GpuMesh>,
    only: Option<Option<u32>>,
) {
    if let Some((buffer, n)) = instances {
        pass.set_vertex_buffer(0, buffer.slice(..));
        let range = match only {
            None => 0..*n,
            Some(k) => k.map_or(0..0, |k| k..k + 1),
        };
        if !range.is_empty() {
            pass.draw(0..QUAD_VERTICES, range);
        }
    }
    if let Some(mesh) = mesh {
        pass.set_vertex_buffer(0, mesh.vertices.slice(..));
        pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..mesh.count, 0, 0..1);
    }
}
