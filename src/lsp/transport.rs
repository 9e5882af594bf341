//! The base protocol: messages framed by a `Content-Length` header. Read here
//! rather than with `lsp_server::Message::read` so that a frame that is not a
//! JSON-RPC message is answered with an error and the next frame is read,
//! instead of ending the server.

use lsp_server::{ErrorCode, Message, RequestId};
use std::io::{self, BufRead, Write};

/// A body larger than this is refused (and skipped) rather than buffered.
const MAX_BODY: usize = 64 << 20;

/// One frame read from the client.
pub enum Incoming {
    /// A well-formed request, notification or response.
    Message(Message),
    /// A frame that is not one: the JSON-RPC error to answer with, and the
    /// request's id when it could be read.
    Malformed { id: Option<RequestId>, code: ErrorCode, message: String },
}

/// The next frame; `None` at the end of the input.
///
/// # Errors
/// When the input cannot be read.
pub fn read(input: &mut impl BufRead) -> io::Result<Option<Incoming>> {
    let mut length: Option<Result<usize, String>> = None;
    let mut bytes = Vec::new();
    let mut started = false;
    let mut bad_header = None;
    loop {
        bytes.clear();
        if read_line(input, &mut bytes)? == 0 {
            // The end of the input, possibly inside a header.
            return Ok(None);
        }
        // Bytes that are not text (or a line past the limit) make the frame malformed, not the input unreadable.
        let line = match std::str::from_utf8(&bytes) {
            Ok(line) if bytes.len() <= MAX_HEADER_LINE => line,
            Ok(_) => {
                bad_header = Some(format!("a header line longer than {MAX_HEADER_LINE} bytes"));
                started = true;
                continue;
            }
            Err(_) => {
                bad_header = Some("a header line that is not UTF-8 text".into());
                started = true;
                continue;
            }
        };
        let header = line.trim_end_matches(['\r', '\n']);
        if header.is_empty() {
            if started {
                break;
            }
            // Blank lines between frames are skipped.
            continue;
        }
        started = true;
        if let Some((name, value)) = header.split_once(':') {
            if name.trim().eq_ignore_ascii_case("content-length") {
                length = Some(value.trim().parse().map_err(|_| format!("bad Content-Length `{}`", value.trim())));
            }
        }
    }
    if let Some(message) = bad_header {
        // The body's length may be unknown: what follows is read as the next frame's header.
        if let Some(Ok(n)) = length {
            io::copy(&mut io::Read::take(&mut *input, n as u64), &mut io::sink())?;
        }
        return Ok(Some(malformed(ErrorCode::ParseError, message)));
    }
    let length = match length {
        Some(Ok(n)) => n,
        Some(Err(message)) => return Ok(Some(malformed(ErrorCode::ParseError, message))),
        None => return Ok(Some(malformed(ErrorCode::ParseError, "a header without Content-Length".into()))),
    };
    if length > MAX_BODY {
        io::copy(&mut io::Read::take(&mut *input, length as u64), &mut io::sink())?;
        return Ok(Some(malformed(ErrorCode::InvalidRequest, format!("a message of {length} bytes is too large"))));
    }
    let mut body = vec![0; length];
    input.read_exact(&mut body)?;
    Ok(Some(decode(&body)))
}

/// The longest header line kept; the rest of a longer one is read and dropped.
const MAX_HEADER_LINE: usize = 8 << 10;

/// One line of bytes up to and including `\n` into `line` (at most [`MAX_HEADER_LINE`] + 1 of them kept); the bytes
/// read, 0 at the end of the input.
fn read_line(input: &mut impl BufRead, line: &mut Vec<u8>) -> io::Result<usize> {
    let mut total = 0;
    loop {
        let (done, used) = {
            let available = input.fill_buf()?;
            if available.is_empty() {
                return Ok(total);
            }
            let (done, used) = match available.iter().position(|&b| b == b'\n') {
                Some(i) => (true, i + 1),
                None => (false, available.len()),
            };
            let room = (MAX_HEADER_LINE + 1).saturating_sub(line.len());
            line.extend_from_slice(&available[..used.min(room)]);
            (done, used)
        };
        input.consume(used);
        total += used;
        if done {
            return Ok(total);
        }
    }
}

fn malformed(code: ErrorCode, message: String) -> Incoming {
    Incoming::Malformed { id: None, code, message }
}

/// A frame's body as a message, or the error that answers it.
fn decode(body: &[u8]) -> Incoming {
    let value: serde_json::Value = match serde_json::from_slice(body) {
        Ok(v) => v,
        Err(e) => return malformed(ErrorCode::ParseError, format!("the message is not JSON: {e}")),
    };
    let id = match value.get("id") {
        Some(serde_json::Value::Number(n)) => n.as_i64().and_then(|n| i32::try_from(n).ok()).map(RequestId::from),
        Some(serde_json::Value::String(s)) => Some(RequestId::from(s.clone())),
        _ => None,
    };
    match serde_json::from_value::<Message>(value) {
        Ok(message) => Incoming::Message(message),
        Err(e) => Incoming::Malformed {
            id,
            code: ErrorCode::InvalidRequest,
            message: format!("not a JSON-RPC request, notification or response: {e}"),
        },
    }
}

/// Writes one message.
///
/// # Errors
/// When the output cannot be written.
pub fn write(output: &mut impl Write, message: &Message) -> io::Result<()> {
    message.write(output)
}

/// Writes the error response to a frame that had no readable id (`"id": null`, as JSON-RPC asks).
///
/// # Errors
/// When the output cannot be written.
pub fn write_error_without_id(output: &mut impl Write, code: ErrorCode, message: &str) -> io::Result<()> {
    let body = serde_json::json!({
        "jsonrpc": "2.0",
        "id": null,
        "error": { "code": code as i32, "message": message },
    })
    .to_string();
    write!(output, "Content-Length: {}\r\n\r\n{body}", body.len())?;
    output.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(body: &str) -> String {
        format!("Content-Length: {}\r\n\r\n{body}", body.len())
    }

    #[test]
    fn a_bad_frame_does_not_lose_the_next() {
        let text = [
            frame("{not json"),
            frame(r#"{"jsonrpc":"2.0","id":7,"params":{}}"#),
            "Content-Type: x\r\n\r\n".to_string(),
            frame(r#"{"jsonrpc":"2.0","method":"exit"}"#),
        ]
        .concat();
        let mut input = io::Cursor::new(text.into_bytes());
        let mut kinds = Vec::new();
        while let Some(frame) = read(&mut input).unwrap() {
            kinds.push(match frame {
                Incoming::Message(Message::Notification(n)) => n.method,
                Incoming::Message(other) => format!("{other:?}"),
                Incoming::Malformed { id, code, .. } => format!("{code:?} {id:?}"),
            });
        }
        assert_eq!(kinds, ["ParseError None", "InvalidRequest Some(RequestId(I32(7)))", "ParseError None", "exit"]);
    }

    #[test]
    fn bytes_that_are_not_text_in_a_header_are_a_bad_frame() {
        let body = r#"{"jsonrpc":"2.0","method":"exit"}"#;
        let mut text = b"X-Junk: \xff\xfe\x80\r\n".to_vec();
        text.extend(frame(body).into_bytes());
        text.extend(format!("X-Long: {}\r\n", "y".repeat(3 * MAX_HEADER_LINE)).into_bytes());
        text.extend(frame(body).into_bytes());
        text.extend(frame(body).into_bytes());
        let mut input = io::Cursor::new(text);
        let mut kinds = Vec::new();
        while let Some(frame) = read(&mut input).expect("a read input never fails") {
            kinds.push(match frame {
                Incoming::Message(Message::Notification(n)) => n.method,
                Incoming::Message(other) => format!("{other:?}"),
                Incoming::Malformed { message, .. } => message,
            });
        }
        assert_eq!(
            kinds,
            [
                "a header line that is not UTF-8 text".to_string(),
                format!("a header line longer than {MAX_HEADER_LINE} bytes"),
                "exit".to_string()
            ]
        );
    }
}
