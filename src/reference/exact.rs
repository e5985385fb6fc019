//! The exact ray through one pixel's centre, cast as [`super::render`] casts it (the same
//! [`Caster`], hit and texture filter): the pixel inspector's `f64_exact` column.

use std::sync::Arc;

use glam::DVec3;

use super::ReferenceError;
use super::texture::MipTexture;
use super::{Caster, Hit};
use crate::scene::{Object, Params};
use crate::shading::{Surface, decode_texture};

/// Which exact shape a ray hit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    Sphere,
    Floor,
    /// A model's triangle (its normal interpolated from the vertices').
    Model,
}

/// What the exact ray through a pixel centre meets.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactHit {
    pub shape: Shape,
    pub position: DVec3,
    /// The exact unit normal of the shape (a model's: its vertex normals interpolated at
    /// the hit, then normalised).
    pub normal: DVec3,
    pub uv: [f64; 2],
    /// The filtered texel before the shader's decode (after the texture format's) and the
    /// material colour after it; `None` untextured.
    pub texel_raw: Option<DVec3>,
    pub texel_decoded: Option<DVec3>,
    /// The material colour `shade` uses: the decoded texel or the base colour.
    pub base: DVec3,
    /// The filtered specular map's value (red channel, after its format's decode); `None`
    /// without a map.
    pub specular_map: Option<f64>,
}

impl ExactHit {
    /// The point as [`crate::shading::shade`] takes it.
    pub fn surface(&self) -> Surface {
        Surface { position: self.position, normal: self.normal, base: self.base }
    }
}

/// Casts exact rays through pixel centres of one `width × height` image of `params`. It owns
/// a copy of the params and keeps the loaded texture, so a window may keep one per view and
/// cast a few rays per frame: [`ExactRays::update`] reloads the texture only when the
/// texture's params (or the model) change.
#[derive(Debug, Clone)]
pub struct ExactRays {
    params: Params,
    width: u32,
    height: u32,
    rays: super::Rays,
    texture: Option<Arc<MipTexture>>,
    specular_map: Option<Arc<MipTexture>>,
    model: Option<Arc<super::bvh::Bvh>>,
}

impl ExactRays {
    pub fn new(params: &Params, width: u32, height: u32) -> Result<Self, ReferenceError> {
        crate::scene::check_size(width, height)?;
        params.validate()?;
        let caster = Caster::new(params, width, height)?;
        let (rays, texture, specular_map, model) = (caster.rays, caster.texture, caster.specular_map, caster.model);
        Ok(Self { params: params.clone(), width, height, rays, texture, specular_map, model })
    }

    /// Follows new params or a new size, keeping the texture where its params are unchanged.
    pub fn update(&mut self, params: &Params, width: u32, height: u32) -> Result<(), ReferenceError> {
        if *params == self.params && (width, height) == (self.width, self.height) {
            return Ok(());
        }
        if params.texture != self.params.texture
            || params.specular_map != self.params.specular_map
            || params.scene.object != self.params.scene.object
        {
            *self = Self::new(params, width, height)?;
            return Ok(());
        }
        crate::scene::check_size(width, height)?;
        params.validate()?;
        self.rays = super::Rays::new(&params.camera, width, height);
        (self.params, self.width, self.height) = (params.clone(), width, height);
        Ok(())
    }

    /// The params the rays are cast for.
    pub fn params(&self) -> &Params {
        &self.params
    }

    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// The ray through the centre (x + 0.5, y + 0.5) of pixel (x, y), 0-based from the
    /// top-left: `None` where it meets nothing (the background).
    pub fn pixel(&self, x: u32, y: u32) -> Result<Option<ExactHit>, ReferenceError> {
        if x >= self.width || y >= self.height {
            return Err(ReferenceError::Probe { x, y, width: self.width, height: self.height });
        }
        let p = &self.params;
        let caster = Caster {
            params: p,
            rays: self.rays.clone(),
            texture: self.texture.clone(),
            specular_map: self.specular_map.clone(),
            model: self.model.clone(),
        };
        let (px, py) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
        // Bounded and at a one-pixel footprint, as `render`'s centre sample.
        let Some(hit) = caster.cast(px, py, true) else { return Ok(None) };
        let texel_raw = caster.texel(&hit, px, py, 1.0);
        let specular_map = caster.specular_map(&hit, px, py, 1.0);
        let texel_decoded = texel_raw.map(|raw| decode_texture(raw, p.texture.decode, p.texture.gamma));
        let Hit { position, normal, uv, .. } = hit;
        let shape = match p.scene.object {
            Object::Sphere | Object::Spheres => Shape::Sphere,
            Object::Floor => Shape::Floor,
            Object::TorusKnot | Object::Model(_) => Shape::Model,
        };
        let base = texel_decoded.unwrap_or(DVec3::from(p.base_color));
        Ok(Some(ExactHit { shape, position, normal, uv, texel_raw, texel_decoded, base, specular_map }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_centre_ray_of_the_default_scene_meets_the_sphere_facing_the_eye() {
        let p = Params::default();
        let rays = ExactRays::new(&p, 641, 481).expect("rays");
        let hit = rays.pixel(320, 240).expect("inside").expect("hit");
        assert_eq!(hit.shape, Shape::Sphere);
        assert!((hit.position - DVec3::Z).length() < 1e-12);
        assert!((hit.normal - DVec3::Z).length() < 1e-12);
        assert_eq!(hit.texel_raw, None);
        assert_eq!(hit.base, DVec3::from(p.base_color));
        assert_eq!(rays.pixel(0, 0).expect("inside"), None);
        assert!(matches!(rays.pixel(641, 0), Err(ReferenceError::Probe { width: 641, .. })));
        // New params and size follow; the same ray then meets the sphere elsewhere.
        let mut moved = rays.clone();
        let mut q = p.clone();
        q.camera.yaw = 90.0;
        moved.update(&q, 641, 481).expect("update");
        let hit = moved.pixel(320, 240).expect("inside").expect("hit");
        assert!((hit.position - DVec3::X).length() < 1e-12);
        moved.update(&q, 10, 10).expect("update");
        assert!(moved.pixel(320, 240).is_err());
    }

    #[test]
    fn update_keeps_the_texture_unless_its_params_change() {
        let mut p = crate::presets::load("srgb-texture-on").expect("preset");
        let mut rays = ExactRays::new(&p, 64, 48).expect("rays");
        let texture = rays.texture.clone().expect("textured");
        p.camera.pitch += 5.0;
        rays.update(&p, 64, 48).expect("update");
        assert!(Arc::ptr_eq(&texture, rays.texture.as_ref().expect("textured")));
        p.texture.source = Some(crate::scene::TextureSource::Solid([1, 2, 3]));
        rays.update(&p, 64, 48).expect("update");
        assert!(!Arc::ptr_eq(&texture, rays.texture.as_ref().expect("textured")));
    }
}
