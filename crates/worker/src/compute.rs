//! Where training runs: the browser's WebGPU adapter when there is one, else the CPU (burn's flex
//! backend compiled to wasm). Acquired once per page: wgpu cannot be initialised twice.

use burn::prelude::Device;
use burn::tensor::wgpu::wgpu;
use motif_gan::fit::Limit;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use wasm_bindgen::JsCast;

#[derive(Clone)]
pub struct Compute {
    pub device: Device,
    /// What the panel says about the device, e.g. "WebGPU: SwiftShader Device".
    pub label: String,
    pub gpu: bool,
    /// What the largest buffer of a run may hold: the GPU's limit, or wasm memory's on the CPU.
    pub limit: Limit,
    /// Set by wgpu's device-lost callback; training then moves to the CPU.
    pub lost: Arc<AtomicBool>,
}

impl Compute {
    pub fn is_lost(&self) -> bool {
        self.lost.load(Ordering::Relaxed)
    }

    pub fn cpu(reason: &str) -> Compute {
        Compute {
            device: Device::flex(),
            label: format!("CPU (burn's flex backend in wasm): {reason}. Training works, only slower."),
            gpu: false,
            limit: Limit::Wasm,
            lost: Arc::default(),
        }
    }
}

/// Finds the WebGPU adapter, or says why the CPU is used.
pub async fn acquire() -> Compute {
    if navigator_gpu().is_none() {
        return Compute::cpu("this browser offers no WebGPU");
    }
    match Device::wgpu_options().init_with_setup_async().await {
        Ok((device, setup)) => {
            let info = setup.adapter.get_info();
            let name = match info.name.is_empty() {
                true => adapter_name().await.unwrap_or_else(|| "unnamed adapter".into()),
                false => info.name.clone(),
            };
            let fallback = if info.device_type == wgpu::DeviceType::Cpu { " (software fallback adapter)" } else { "" };
            let lost = Arc::<AtomicBool>::default();
            let flag = lost.clone();
            // Runs on some later turn of the event loop; the training loop polls the flag.
            setup.device.set_device_lost_callback(move |_reason, _message| flag.store(true, Ordering::Relaxed));
            let limit = Limit::gpu(&setup.device.limits());
            Compute { device, label: format!("WebGPU: {name}{fallback}"), gpu: true, limit, lost }
        }
        // wgpu's message lists every backend it tried; the gist is that WebGPU gave no adapter.
        Err(error) => {
            web_sys::console::warn_1(&format!("WebGPU: {error}").into());
            Compute::cpu("WebGPU offers no adapter here")
        }
    }
}

/// The adapter's name from the browser's `GPUAdapterInfo`, which wgpu leaves out: its description,
/// else vendor and architecture ("google swiftshader"), as much as the browser reveals.
async fn adapter_name() -> Option<String> {
    let gpu = navigator_gpu()?;
    let request = property(&gpu, "requestAdapter")?.dyn_into::<js_sys::Function>().ok()?;
    let promise = request.call0(&gpu).ok()?.dyn_into::<js_sys::Promise>().ok()?;
    let adapter = wasm_bindgen_futures::JsFuture::from(promise).await.ok()?;
    let info = property(&adapter, "info")?;
    let field = |key| property(&info, key).and_then(|v| v.as_string()).unwrap_or_default();
    let description = field("description");
    let name = match description.is_empty() {
        true => format!("{} {}", field("vendor"), field("architecture")).trim().to_string(),
        false => description,
    };
    (!name.is_empty()).then_some(name)
}

/// `navigator.gpu`, looked up on whatever global this runs in (it runs in the engine worker).
fn navigator_gpu() -> Option<wasm_bindgen::JsValue> {
    let gpu = property(&property(&js_sys::global(), "navigator")?, "gpu")?;
    (!gpu.is_undefined() && !gpu.is_null()).then_some(gpu)
}

fn property(object: &wasm_bindgen::JsValue, key: &str) -> Option<wasm_bindgen::JsValue> {
    js_sys::Reflect::get(object, &key.into()).ok()
}
