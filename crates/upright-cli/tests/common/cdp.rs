//! A small Chrome DevTools Protocol client for the browser test: starts headless
//! Chromium, speaks WebSocket (RFC 6455, client side, text frames) to it, sends commands
//! and collects events.

use serde_json::{json, Value};
use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// The Chromium to use: `$UPRIGHT_CHROMIUM`, else `chromium` or `chromium-browser` on the
/// PATH, else `/usr/bin/chromium`.
pub fn find_chromium() -> Option<String> {
    if let Ok(p) = std::env::var("UPRIGHT_CHROMIUM") {
        return Some(p);
    }
    let path = std::env::var_os("PATH")?;
    for dir in std::env::split_paths(&path) {
        for name in ["chromium", "chromium-browser"] {
            let p = dir.join(name);
            if p.is_file() {
                return Some(p.display().to_string());
            }
        }
    }
    std::path::Path::new("/usr/bin/chromium")
        .is_file()
        .then(|| "/usr/bin/chromium".to_string())
}

/// A running headless browser and a page session.
pub struct Browser {
    child: Child,
    stream: TcpStream,
    next_id: u64,
    session: Option<String>,
    /// Every event received so far (method, params).
    pub events: Vec<(String, Value)>,
    _profile: tempdir::Dir,
}

mod tempdir {
    /// A folder removed on drop.
    pub struct Dir(pub std::path::PathBuf);
    impl Drop for Dir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

impl Browser {
    /// Starts `chromium` headless with a fresh profile and opens a page session.
    pub fn start(chromium: &str) -> Result<Self, String> {
        let profile = std::env::temp_dir().join(format!("upright-chromium-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&profile);
        let mut child = Command::new(chromium)
            .args([
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--disable-quic",
                "--no-first-run",
                "--disable-background-networking",
                "--disable-component-update",
                "--disable-sync",
                "--remote-debugging-port=0",
                "--window-size=1400,1000",
            ])
            .arg(format!("--user-data-dir={}", profile.display()))
            .arg("about:blank")
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| format!("{chromium}: cannot start: {e}"))?;
        let stderr = child.stderr.take().ok_or("no stderr")?;
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stderr).lines().map_while(Result::ok) {
                if let Some(url) = line.split("DevTools listening on ").nth(1) {
                    let _ = tx.send(url.trim().to_string());
                }
            }
        });
        let url = rx
            .recv_timeout(Duration::from_secs(30))
            .map_err(|_| "Chromium did not print its DevTools address within 30 s".to_string())?;
        let rest = url
            .strip_prefix("ws://")
            .ok_or(format!("unexpected address {url}"))?;
        let (host, path) = rest
            .split_once('/')
            .ok_or(format!("unexpected address {url}"))?;
        let mut stream = TcpStream::connect(host).map_err(|e| format!("{host}: {e}"))?;
        stream
            .set_read_timeout(Some(Duration::from_secs(30)))
            .map_err(|e| e.to_string())?;
        let request = format!(
            "GET /{path} HTTP/1.1\r\nHost: {host}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n\
             Sec-WebSocket-Key: dXByaWdodC1yZXBvcnQtdA==\r\nSec-WebSocket-Version: 13\r\n\r\n"
        );
        stream
            .write_all(request.as_bytes())
            .map_err(|e| e.to_string())?;
        let mut head = Vec::new();
        let mut byte = [0u8; 1];
        while !head.ends_with(b"\r\n\r\n") {
            stream
                .read_exact(&mut byte)
                .map_err(|e| format!("handshake: {e}"))?;
            head.push(byte[0]);
        }
        let head = String::from_utf8_lossy(&head);
        if !head.starts_with("HTTP/1.1 101") {
            return Err(format!("WebSocket handshake refused: {head}"));
        }
        let mut b = Self {
            child,
            stream,
            next_id: 0,
            session: None,
            events: Vec::new(),
            _profile: tempdir::Dir(profile),
        };
        let target = b.call("Target.createTarget", json!({"url": "about:blank"}))?;
        let id = target["targetId"]
            .as_str()
            .ok_or("no targetId")?
            .to_string();
        let attached = b.call(
            "Target.attachToTarget",
            json!({"targetId": id, "flatten": true}),
        )?;
        b.session = Some(
            attached["sessionId"]
                .as_str()
                .ok_or("no sessionId")?
                .to_string(),
        );
        Ok(b)
    }

    fn send_frame(&mut self, text: &str) -> Result<(), String> {
        let payload = text.as_bytes();
        let mask = [0x55u8, 0x70, 0x72, 0x69];
        let mut frame = vec![0x81u8];
        match payload.len() {
            n if n < 126 => frame.push(0x80 | n as u8),
            n if n < 65536 => {
                frame.push(0x80 | 126);
                frame.extend_from_slice(&(n as u16).to_be_bytes());
            }
            n => {
                frame.push(0x80 | 127);
                frame.extend_from_slice(&(n as u64).to_be_bytes());
            }
        }
        frame.extend_from_slice(&mask);
        frame.extend(payload.iter().enumerate().map(|(i, b)| b ^ mask[i % 4]));
        self.stream.write_all(&frame).map_err(|e| e.to_string())
    }

    fn read_message(&mut self) -> Result<Value, String> {
        let mut message = Vec::new();
        loop {
            let mut h = [0u8; 2];
            self.stream
                .read_exact(&mut h)
                .map_err(|e| format!("read: {e}"))?;
            let fin = h[0] & 0x80 != 0;
            let opcode = h[0] & 0x0f;
            let mut len = (h[1] & 0x7f) as u64;
            if len == 126 {
                let mut e = [0u8; 2];
                self.stream.read_exact(&mut e).map_err(|e| e.to_string())?;
                len = u16::from_be_bytes(e) as u64;
            } else if len == 127 {
                let mut e = [0u8; 8];
                self.stream.read_exact(&mut e).map_err(|e| e.to_string())?;
                len = u64::from_be_bytes(e);
            }
            let mut payload = vec![0u8; len as usize];
            self.stream
                .read_exact(&mut payload)
                .map_err(|e| e.to_string())?;
            match opcode {
                0 | 1 => message.extend_from_slice(&payload),
                8 => return Err("the browser closed the connection".into()),
                _ => continue,
            }
            if fin {
                break;
            }
        }
        serde_json::from_slice(&message).map_err(|e| format!("bad JSON from the browser: {e}"))
    }

    /// Sends `method` (to the page session once there is one) and waits for its result,
    /// keeping the events that arrive meanwhile.
    pub fn call(&mut self, method: &str, params: Value) -> Result<Value, String> {
        self.next_id += 1;
        let id = self.next_id;
        let mut msg = json!({"id": id, "method": method, "params": params});
        if let Some(s) = &self.session {
            msg["sessionId"] = json!(s);
        }
        self.send_frame(&msg.to_string())?;
        loop {
            let m = self.read_message()?;
            if m["id"].as_u64() == Some(id) {
                if let Some(e) = m.get("error") {
                    return Err(format!("{method}: {e}"));
                }
                return Ok(m["result"].clone());
            }
            if let Some(ev) = m["method"].as_str() {
                self.events.push((ev.to_string(), m["params"].clone()));
            }
        }
    }

    /// Waits until event `method` has arrived (or `timeout`).
    pub fn wait_for(&mut self, method: &str, timeout: Duration) -> Result<(), String> {
        let start = Instant::now();
        while !self.events.iter().any(|(m, _)| m == method) {
            if start.elapsed() > timeout {
                return Err(format!("no {method} within {timeout:?}"));
            }
            let m = self.read_message()?;
            if let Some(ev) = m["method"].as_str() {
                self.events.push((ev.to_string(), m["params"].clone()));
            }
        }
        Ok(())
    }

    /// The value of JavaScript expression `expr` in the page.
    pub fn eval(&mut self, expr: &str) -> Result<Value, String> {
        let r = self.call(
            "Runtime.evaluate",
            json!({"expression": expr, "returnByValue": true, "awaitPromise": true}),
        )?;
        if let Some(e) = r.get("exceptionDetails") {
            return Err(format!("`{expr}` threw: {e}"));
        }
        Ok(r["result"]["value"].clone())
    }

    /// Console errors, uncaught exceptions and error log entries seen so far.
    pub fn errors(&self) -> Vec<String> {
        self.events
            .iter()
            .filter_map(|(m, p)| match m.as_str() {
                "Runtime.exceptionThrown" => Some(format!("exception: {}", p["exceptionDetails"])),
                "Runtime.consoleAPICalled" if p["type"] == "error" || p["type"] == "assert" => {
                    Some(format!("console.{}: {}", p["type"], p["args"]))
                }
                "Log.entryAdded" if p["entry"]["level"] == "error" => {
                    Some(format!("log: {}", p["entry"]))
                }
                _ => None,
            })
            .collect()
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Decodes standard base64 (the screenshot's encoding).
pub fn base64_decode(text: &str) -> Result<Vec<u8>, String> {
    let value = |c: u8| -> Result<u32, String> {
        Ok(match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' => 62,
            b'/' => 63,
            _ => return Err(format!("not base64: {:?}", c as char)),
        } as u32)
    };
    let bytes: Vec<u8> = text.bytes().filter(|c| !c.is_ascii_whitespace()).collect();
    let mut out = Vec::with_capacity(bytes.len() * 3 / 4);
    for chunk in bytes.chunks(4) {
        let pad = chunk.iter().filter(|&&c| c == b'=').count();
        let mut n = 0u32;
        for (i, &c) in chunk.iter().enumerate() {
            let v = if c == b'=' { 0 } else { value(c)? };
            n |= v << (18 - 6 * i);
        }
        let b = n.to_be_bytes();
        out.extend_from_slice(&b[1..4 - pad]);
    }
    Ok(out)
}
