// The analytic sphere (`Quality.sphere = Analytic`): composed after `render.wgsl` and
// `inspect.wgsl`, whose lighting (`fragment_terms` → `light_point`), material
// (`material_base`, `specular_map_value`, `mapped_specular`), output (`encode_output`) and
// false colour (`term_value`) it calls, so it shades exactly as `fs_main` does. Each sphere
// is one instance of a quad that bounds its perspective silhouette; each fragment ray-casts
// the exact sphere and writes the hit's depth. The renderer falls back to the mesh where this
// cannot work (per-vertex lighting, the pixel probe, a camera at or inside a sphere).

// Samples per pixel of the target (1 or 4): the ray test runs per sample and writes the
// coverage into sample_mask.
override SPHERE_SAMPLES: u32 = 1u;
// The quad's half side over the silhouette circle's radius: a hair more, so no pixel on
// the exact silhouette falls outside the quad by rounding.
const SPHERE_QUAD_MARGIN: f32 = 1.001;

// Vulkan's standard 4-sample positions (lavapipe's), from the pixel centre, y down.
const SAMPLE_OFFSETS = array<vec2f, 4>(
    vec2f(-0.125, -0.375), vec2f(0.375, -0.125), vec2f(-0.375, 0.125), vec2f(0.125, 0.375),
);

struct SphereVertexOut {
    @builtin(position) @invariant clip: vec4f,
    // The ray from the eye to the quad's point, over clip w, interpolated linearly in screen
    // space: a ray direction affine in the pixel position, so its screen derivatives give
    // every sample's ray exactly.
    @location(0) @interpolate(linear) ray: vec3f,
    // Centre and radius.
    @location(1) @interpolate(flat) sphere: vec4f,
    // Rows z and w of clip_from_world, for the fragment's depth. Not read from the uniform in
    // the fragment shader: there, lavapipe (Mesa 22.3.6) leaks about 1.1 MB at every draw of
    // the general pipeline (allocations on its queue thread never freed, by heaptrack; most
    // likely its draw-time inlining of uniforms into a new shader), which made the window's
    // resident memory grow without bound while the general shader stood in.
    @location(2) @interpolate(flat) depth_z: vec4f,
    @location(3) @interpolate(flat) depth_w: vec4f,
}

// The corners of the quad's two triangles, counter-clockwise.
const QUAD = array<vec2f, 6>(
    vec2f(-1.0, -1.0), vec2f(1.0, -1.0), vec2f(1.0, 1.0), vec2f(-1.0, -1.0), vec2f(1.0, 1.0), vec2f(-1.0, 1.0),
);

// The quad lies in the plane of the circle where the tangent cone from the eye touches the
// sphere, a square around that circle: the cone through it contains every ray that hits the
// sphere, and that plane is beyond the sphere's near cap, so a sphere in front of the near
// plane has all its pixels' quad points in front of it too.
@vertex
fn vs_sphere(@builtin(vertex_index) index: u32, @location(0) sphere: vec4f) -> SphereVertexOut {
    let r = sphere.w;
    let to_centre = sphere.xyz - globals.eye;
    let d = length(to_centre);
    let w = to_centre / d;
    let along = d - r * r / d;
    let radius = r * sqrt(max(d * d - r * r, 0.0)) / d * SPHERE_QUAD_MARGIN;
    let up = select(vec3f(0.0, 1.0, 0.0), vec3f(1.0, 0.0, 0.0), abs(w.y) > 0.9);
    let u = normalize(cross(w, up));
    let v = cross(w, u);
    let corner = QUAD[index];
    let world = globals.eye + w * along + (u * corner.x + v * corner.y) * radius;
    var out: SphereVertexOut;
    out.clip = globals.clip_from_world * vec4f(world, 1.0);
    out.ray = (world - globals.eye) / out.clip.w;
    out.sphere = sphere;
    let m = globals.clip_from_world;
    out.depth_z = vec4f(m[0].z, m[1].z, m[2].z, m[3].z);
    out.depth_w = vec4f(m[0].w, m[1].w, m[2].w, m[3].w);
    return out;
}

struct SphereHit {
    hit: bool,
    // The hit relative to the centre, or on a miss the silhouette point nearest the ray (a
    // partly covered pixel whose centre misses is shaded there, on the sphere).
    relative: vec3f,
}

// The ray from the eye along `ray` against the sphere, in the closest-point form (Ray
// Tracing Gems, ch. 7): the discriminant is r² − |closest|², relative to the centre, with no
// b² − c cancellation.
fn sphere_hit(ray: vec3f, sphere: vec4f) -> SphereHit {
    let dir = normalize(ray);
    let from_centre = globals.eye - sphere.xyz;
    let closest = from_centre - dir * dot(from_centre, dir);
    let h2 = sphere.w * sphere.w - dot(closest, closest);
    var out: SphereHit;
    out.hit = h2 >= 0.0;
    out.relative = closest - dir * sqrt(max(h2, 0.0));
    if !out.hit {
        out.relative = closest * (sphere.w / length(closest));
    }
    return out;
}

// The mesh's UV mapping (`mesh::sphere_uv`, `add_sphere`): u = longitude / 2π from +Z,
// v = polar angle / π from +Y; the seam at u = 0.
fn sphere_uv(n: vec3f) -> vec2f {
    return vec2f(fract(atan2(n.x, n.z) / 6.283185307179586), acos(clamp(n.y, -1.0, 1.0)) / 3.141592653589793);
}

// A screen derivative of u across the seam: where u wraps 1 → 0 between neighbours, the
// derivative of u shifted by a half turn is the true one (the smaller of the two).
fn seam_derivative(du: f32, du_shifted: f32) -> f32 {
    return select(du, du_shifted, abs(du_shifted) < abs(du));
}

// What a sphere fragment is: its point as `fs_main`'s input, its depth and its coverage.
struct SphereSurface {
    vertex: VertexOut,
    depth: f32,
    mask: u32,
}

// The hit at the pixel centre and the samples' coverage. Sets the private uv gradients the
// material's samples read (`sample_material`). Only uniform control flow before the
// derivatives.
fn sphere_surface(in: SphereVertexOut) -> SphereSurface {
    let ray_dx = dpdx(in.ray);
    let ray_dy = dpdy(in.ray);
    let centre = sphere_hit(in.ray, in.sphere);
    let n = centre.relative / in.sphere.w;
    let uv = sphere_uv(n);
    let shifted = fract(uv.x + 0.5);
    uv_gradient = vec4f(
        seam_derivative(dpdx(uv.x), dpdx(shifted)), dpdx(uv.y), seam_derivative(dpdy(uv.x), dpdy(shifted)), dpdy(uv.y),
    );
    var s: SphereSurface;
    s.mask = select(0u, 1u, centre.hit);
    if SPHERE_SAMPLES > 1u {
        s.mask = 0u;
        for (var i = 0u; i < min(SPHERE_SAMPLES, 4u); i++) {
            let o = SAMPLE_OFFSETS[i];
            if sphere_hit(in.ray + ray_dx * o.x + ray_dy * o.y, in.sphere).hit {
                s.mask |= 1u << i;
            }
        }
    }
    let world = in.sphere.xyz + centre.relative;
    let p = vec4f(world, 1.0);
    s.depth = dot(in.depth_z, p) / dot(in.depth_w, p);
    s.vertex.clip = in.clip;
    s.vertex.world = world;
    s.vertex.normal = n;
    s.vertex.uv = uv;
    s.vertex = with_vectors(s.vertex);
    return s;
}

struct SphereFragment {
    @location(0) color: vec4f,
    @builtin(frag_depth) depth: f32,
    @builtin(sample_mask) mask: u32,
}

// fs_main on the ray-cast point: the same terms, material and encode, per pixel (shaded once
// at the centre, as the mesh is under MSAA), coverage per sample.
@fragment
fn fs_sphere(in: SphereVertexOut) -> SphereFragment {
    let s = sphere_surface(in);
    let out = SphereFragment(fragment_color(fragment_terms(s.vertex, VertexSplit()), s.vertex.uv), s.depth, s.mask);
    // Last: a discard before the texture samples would make their control flow non-uniform.
    if s.mask == 0u {
        discard;
    }
    return out;
}

// False colour (`fs_term`) on the ray-cast point.
@fragment
fn fs_sphere_term(in: SphereVertexOut) -> SphereFragment {
    let s = sphere_surface(in);
    let out = SphereFragment(vec4f(term_value(s.vertex, VertexSplit()), 1.0, 0.0, 1.0), s.depth, s.mask);
    if s.mask == 0u {
        discard;
    }
    return out;
}

// The pixel probe (`fs_probe`) on the ray-cast point, drawn in a 1×1 scissor for the one
// sphere the renderer finds visible there (`sphere::visible_sphere`), so no hidden sphere's
// fragment writes the slots: with frag_depth there is no early depth test to stop it. The
// probe keeps sample 0 (its pipeline's mask): a fragment whose sample 0 misses is no hit.
@fragment
fn fs_sphere_probe(in: SphereVertexOut) -> SphereFragment {
    let s = sphere_surface(in);
    // Called on every path (its texture samples need uniform control flow), undone on a miss.
    let color = probe_fragment(s.vertex, VertexSplit(), true);
    if (s.mask & 1u) == 0u {
        probe_out[PROBE_HEADER] = vec4f(0.0);
    }
    return SphereFragment(color, s.depth, s.mask);
}
