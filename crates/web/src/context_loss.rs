//! WebGL2 context loss: wgpu's GL backend does not notice a lost context, so the canvas'
//! `webglcontextlost` / `webglcontextrestored` events are watched here. The lost event's default
//! is prevented — without that the browser never restores the context.

use std::cell::Cell;
use std::rc::Rc;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

/// Flags set by the canvas' context events (kept alive with their listeners).
pub struct ContextLossWatch {
    lost: Rc<Cell<bool>>,
    restored: Rc<Cell<bool>>,
    _on_lost: Closure<dyn FnMut(JsValue)>,
    _on_restored: Closure<dyn FnMut(JsValue)>,
}

impl ContextLossWatch {
    /// Listens on `canvas`; `None` when the listeners cannot be added.
    pub fn on(canvas: &HtmlCanvasElement) -> Option<Self> {
        let lost = Rc::new(Cell::new(false));
        let restored = Rc::new(Cell::new(false));
        let (lost_flag, restored_flag) = (lost.clone(), restored.clone());
        let on_lost = Closure::<dyn FnMut(JsValue)>::new(move |event: JsValue| {
            call_method(&event, "preventDefault", &[]);
            lost_flag.set(true);
            restored_flag.set(false);
            web_sys::console::warn_1(&JsValue::from_str("rm501: WebGL2 context lost"));
        });
        let restored_flag = restored.clone();
        let on_restored = Closure::<dyn FnMut(JsValue)>::new(move |_event: JsValue| {
            restored_flag.set(true);
            web_sys::console::info_1(&JsValue::from_str("rm501: WebGL2 context restored"));
        });
        canvas
            .add_event_listener_with_callback("webglcontextlost", on_lost.as_ref().unchecked_ref())
            .ok()?;
        canvas
            .add_event_listener_with_callback(
                "webglcontextrestored",
                on_restored.as_ref().unchecked_ref(),
            )
            .ok()?;
        Some(Self {
            lost,
            restored,
            _on_lost: on_lost,
            _on_restored: on_restored,
        })
    }

    /// The context was lost (and the view not yet dropped for it).
    pub fn is_lost(&self) -> bool {
        self.lost.get()
    }

    /// The browser gave the context back after a loss.
    pub fn is_restored(&self) -> bool {
        self.restored.get()
    }

    /// Forget both events (a re-creation starts now).
    pub fn reset(&self) {
        self.lost.set(false);
        self.restored.set(false);
    }
}

/// Loses the canvas' WebGL2 context through `WEBGL_lose_context` and restores it after
/// `restore_after_ms` (for tests of the recovery). `false` when the extension is missing.
pub fn simulate_loss(canvas: &HtmlCanvasElement, restore_after_ms: i32) -> bool {
    let Some(context) = call_method(canvas, "getContext", &[JsValue::from_str("webgl2")]) else {
        return false;
    };
    let Some(extension) = call_method(
        &context,
        "getExtension",
        &[JsValue::from_str("WEBGL_lose_context")],
    ) else {
        return false;
    };
    if extension.is_null() || extension.is_undefined() {
        return false;
    }
    call_method(&extension, "loseContext", &[]);
    let restore = Closure::once_into_js(move || {
        call_method(&extension, "restoreContext", &[]);
    });
    web_sys::window().is_some_and(|window| {
        window
            .set_timeout_with_callback_and_timeout_and_arguments_0(
                restore.unchecked_ref(),
                restore_after_ms,
            )
            .is_ok()
    })
}

/// `target[name](...args)`, `None` when it is no function or throws.
fn call_method(target: &JsValue, name: &str, args: &[JsValue]) -> Option<JsValue> {
    let function: js_sys::Function = js_sys::Reflect::get(target, &JsValue::from_str(name))
        .ok()?
        .dyn_into()
        .ok()?;
    let args: js_sys::Array = args.iter().collect();
    function.apply(target, &args).ok()
}
