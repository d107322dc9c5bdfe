//! Devices: flex (pure-Rust CPU) or wgpu (Vulkan/Metal/DX natively, WebGPU in the browser).
//! The engine takes any of them; this only opens them and names the adapter.

use burn::prelude::*;

/// An opened wgpu device.
#[derive(Clone)]
pub struct Gpu {
    pub device: Device,
    /// e.g. "llvmpipe (LLVM 15.0.6, 256 bits)" on lavapipe.
    pub adapter: String,
    /// What its largest buffer may hold ([`crate::fit`]).
    pub limit: crate::fit::Limit,
}

/// The wgpu device at the adapter's own limits, as burn opens it. Opened once per process: later
/// calls return the same device.
#[cfg(not(target_arch = "wasm32"))]
pub fn wgpu() -> Result<Gpu, String> {
    use std::sync::OnceLock;
    static WGPU: OnceLock<Result<Gpu, String>> = OnceLock::new();
    WGPU.get_or_init(|| {
        let (device, setup) = Device::wgpu_options().init_with_setup().map_err(|e| format!("no wgpu device: {e}"))?;
        Ok(Gpu { device, adapter: setup.adapter.get_info().name, limit: crate::fit::Limit::gpu(&setup.device.limits()) })
    })
    .clone()
}

/// A wgpu device held to WebGPU's default limits (128 MiB per storage binding, 256 MiB per
/// buffer), whatever the adapter could give: burn asks for the adapter's own limits, so this is
/// how a native run shows what fits a browser that grants only the defaults.
#[cfg(not(target_arch = "wasm32"))]
pub fn wgpu_default_limits() -> Result<Gpu, String> {
    use burn::tensor::wgpu::{WgpuSetup, wgpu};
    let fail = |e: &dyn std::fmt::Display| format!("no wgpu device with default limits: {e}");
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle());
    let adapter = pollster::block_on(instance.request_adapter(&Default::default())).map_err(|e| fail(&e))?;
    let descriptor = wgpu::DeviceDescriptor {
        // What burn's WGSL path enables, minus what a browser lacks.
        required_features: adapter.features().difference(wgpu::Features::MAPPABLE_PRIMARY_BUFFERS),
        required_limits: wgpu::Limits::default(),
        memory_hints: wgpu::MemoryHints::MemoryUsage,
        ..Default::default()
    };
    let (device, queue) = pollster::block_on(adapter.request_device(&descriptor)).map_err(|e| fail(&e))?;
    let (adapter_name, backend) = (adapter.get_info().name, adapter.get_info().backend);
    let limit = crate::fit::Limit::gpu(&device.limits());
    let setup = WgpuSetup { instance, adapter, device, queue, backend };
    let device = Device::wgpu_options().setup(setup).init().map_err(|e| fail(&e))?;
    Ok(Gpu { device, adapter: adapter_name, limit })
}

/// The browser's WebGPU device (call once, before creating any tensor on it).
pub async fn wgpu_async() -> Result<Gpu, String> {
    let (device, setup) = Device::wgpu_options().init_with_setup_async().await.map_err(|e| format!("no WebGPU device: {e}"))?;
    Ok(Gpu { device, adapter: setup.adapter.get_info().name, limit: crate::fit::Limit::gpu(&setup.device.limits()) })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Config, GenerateOptions, Prepared, Preset, Trainer};
    use motif_demo::fixtures::walk;
    use motif_motion::Motion;
    use motif_motion::features::FeatureOptions;

    /// A wgpu device from `open`, or `None` after saying why it is missing (a failure under CI).
    fn lavapipe(open: fn() -> Result<Gpu, String>) -> Option<Gpu> {
        match open() {
            Ok(gpu) => {
                assert!(gpu.adapter.contains("llvmpipe"), "expected Mesa's lavapipe, got adapter {:?}", gpu.adapter);
                Some(gpu)
            }
            Err(e) => {
                // scripts/setup-test.sh installs lavapipe, so under CI this fails.
                motif_testdata::absent(&format!("a wgpu device ({e}; install mesa-vulkan-drivers and libvulkan1)"));
                None
            }
        }
    }

    #[test]
    fn wgpu_on_lavapipe_agrees_with_flex_and_generates() {
        let Some(Gpu { device: gpu, .. }) = lavapipe(wgpu) else { return };
        let prepared = Prepared::new(&walk(40), FeatureOptions::default()).unwrap();
        let config = Config {
            hidden: vec![16, 16, 16],
            iterations: 4,
            check_every: 2,
            coarsest_ratio: 0.3,
            growth: 1.6,
            ..Config::preset(Preset::Fast)
        };
        let first_level = |device: &Device| {
            let mut t = Trainer::new(prepared.train_data(), config.clone(), device).unwrap();
            pollster::block_on(t.step(t.iterations_at(0))).unwrap();
            t.finish().unwrap()
        };
        let (cpu, gpu_gan) = (first_level(&Device::flex()), first_level(&gpu));
        // Same host-drawn weights and noise: only float summation order differs.
        for ((wc, bc), (wg, bg)) in cpu.generators[0].0.iter().zip(&gpu_gan.generators[0].0) {
            for (a, b) in wc.iter().chain(bc).zip(wg.iter().chain(bg)) {
                assert!((a - b).abs() < 1e-3, "flex {a} vs wgpu {b}");
            }
        }
        let out = pollster::block_on(gpu_gan.generate_features(&gpu, 70, 5, 0)).unwrap();
        assert_eq!(out.len(), 70 * gpu_gan.channels);
        assert!(out.iter().all(|v| v.is_finite()));
        let on_cpu = pollster::block_on(gpu_gan.generate_features(&Device::flex(), 70, 5, 0)).unwrap();
        assert!(out.iter().zip(&on_cpu).all(|(a, b)| (a - b).abs() < 1e-2 * (1.0 + b.abs())));
    }

    #[test]
    fn lavapipe_under_default_limits_generates_eight_times_a_long_clip() {
        // Issue 10: dense resampling matrices made 8× of a long clip overflow WebGPU's default
        // 128 MiB storage binding; two-tap resampling keeps every buffer linear in the length.
        let Some(text) = motif_testdata::text("cmu_01_01_fairmotion.bvh") else { return };
        let Some(Gpu { device: gpu, limit, .. }) = lavapipe(wgpu_default_limits) else { return };
        assert_eq!(limit, crate::fit::Limit::Gpu(crate::fit::DEFAULT_MAX_BINDING));
        let motion = Motion::from_bvh(&motif_bvh::read(&text).unwrap());
        assert!(motion.frames() >= 2700, "{} frames", motion.frames());
        let prepared = Prepared::new(&motion, FeatureOptions::default()).unwrap();
        let mut trainer = Trainer::new(prepared.train_data(), Config::preset(Preset::Tiny), &gpu).unwrap();
        while !trainer.is_done() {
            pollster::block_on(trainer.step(20)).unwrap();
        }
        let model = prepared.into_model(trainer.finish().unwrap());
        let frames = 8 * motion.frames();
        assert_eq!(model.check_generation(frames, limit), Ok(()));
        let out = model.generate(&gpu, frames, &GenerateOptions::default()).unwrap();
        assert_eq!(out.frames(), frames);
        assert!(out.is_finite());
    }
}
