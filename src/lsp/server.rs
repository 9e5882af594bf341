//! The server loop: one message at a time, answered before the next is read
//! (every answer takes milliseconds, so nothing runs in the background and
//! nothing needs cancelling), with the protocol's life cycle: `initialize`
//! first, `shutdown` then `exit`.

use super::documents::Documents;
use super::position::{Encoding, LineIndex};
use super::transport::{self, Incoming};
use super::{complete, diagnostics, hover, navigate};
use lsp_server::{ErrorCode, Message, Notification, Request, RequestId, Response};
use lsp_types::notification::{self as note, Notification as _};
use lsp_types::request::{self as req, Request as _};
use lsp_types::{
    CompletionOptions, CompletionResponse, DocumentSymbolResponse, GotoDefinitionResponse, Hover, HoverContents,
    HoverProviderCapability, InitializeParams, InitializeResult, LogMessageParams, MarkupContent, MarkupKind,
    MessageType, OneOf, PositionEncodingKind, PublishDiagnosticsParams, SaveOptions, ServerCapabilities, ServerInfo,
    TextDocumentPositionParams, TextDocumentSyncCapability, TextDocumentSyncKind, TextDocumentSyncOptions,
    TextDocumentSyncSaveOptions, TextEdit, Uri,
};
use serde::de::DeserializeOwned;
use serde_json::Value;
use std::io::{self, BufRead, Write};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Where the server is in the protocol's life cycle.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Phase {
    /// Before `initialize`: every other request is refused.
    Starting,
    /// Answering requests.
    Running,
    /// After `shutdown`: only `exit` is expected.
    ShutDown,
}

/// A request's failure, answered as a JSON-RPC error.
type Failure = (ErrorCode, String);

struct Server<W: Write> {
    output: W,
    phase: Phase,
    encoding: Encoding,
    documents: Documents,
}

/// Serves one client: reads messages from `input` until `exit` (or the end of
/// the input) and writes the answers to `output`. Returns whether the client
/// asked to `shutdown` before `exit`, which is when the server's exit code is 0.
///
/// # Errors
/// When the input cannot be read or the output written; anything the client
/// sends, however malformed, is answered instead.
pub fn serve(mut input: impl BufRead, output: impl Write) -> io::Result<bool> {
    let mut server =
        Server { output, phase: Phase::Starting, encoding: Encoding::Utf16, documents: Documents::default() };
    while let Some(incoming) = transport::read(&mut input)? {
        match incoming {
            Incoming::Malformed { id: Some(id), code, message } => {
                server.send(Response::new_err(id, code as i32, message))?
            }
            Incoming::Malformed { id: None, code, message } => {
                transport::write_error_without_id(&mut server.output, code, &message)?
            }
            Incoming::Message(Message::Request(request)) => server.request(request)?,
            Incoming::Message(Message::Notification(n)) if n.method == note::Exit::METHOD => {
                return Ok(server.phase == Phase::ShutDown);
            }
            Incoming::Message(Message::Notification(n)) => server.notification(n)?,
            // The server sends no requests, so a response answers nothing.
            Incoming::Message(Message::Response(_)) => {}
        }
    }
    Ok(false)
}

fn params<P: DeserializeOwned>(value: Value) -> Result<P, Failure> {
    serde_json::from_value(value).map_err(|e| (ErrorCode::InvalidParams, format!("invalid parameters: {e}")))
}

fn json(value: impl serde::Serialize) -> Result<Value, Failure> {
    serde_json::to_value(value).map_err(|e| (ErrorCode::InternalError, format!("cannot write the answer: {e}")))
}

impl<W: Write> Server<W> {
    fn send(&mut self, message: impl Into<Message>) -> io::Result<()> {
        transport::write(&mut self.output, &message.into())
    }

    fn notify(&mut self, method: &str, params: impl serde::Serialize) -> io::Result<()> {
        self.send(Notification::new(method.to_string(), params))
    }

    fn log(&mut self, typ: MessageType, message: String) -> io::Result<()> {
        self.notify(note::LogMessage::METHOD, LogMessageParams { typ, message })
    }

    fn request(&mut self, request: Request) -> io::Result<()> {
        let Request { id, method, params } = request;
        let answer = match (self.phase, method.as_str()) {
            (Phase::Starting, req::Initialize::METHOD) => self.initialize(params),
            (Phase::Starting, _) => Err((ErrorCode::ServerNotInitialized, "the server is not initialized".into())),
            (Phase::Running, req::Initialize::METHOD) => {
                Err((ErrorCode::InvalidRequest, "the server is already initialized".into()))
            }
            (Phase::Running, req::Shutdown::METHOD) => {
                self.phase = Phase::ShutDown;
                Ok(Value::Null)
            }
            (Phase::Running, _) => {
                // A bug must cost one answer, not the editor's session.
                match catch_unwind(AssertUnwindSafe(|| self.answer(&method, params))) {
                    Ok(answer) => answer,
                    Err(_) => Err((ErrorCode::InternalError, format!("internal error while answering `{method}`"))),
                }
            }
            (Phase::ShutDown, _) => Err((ErrorCode::InvalidRequest, "the server is shut down".into())),
        };
        self.respond(id, answer)
    }

    fn respond(&mut self, id: RequestId, answer: Result<Value, Failure>) -> io::Result<()> {
        let response = match answer {
            Ok(result) => Response::new_ok(id, result),
            Err((code, message)) => Response::new_err(id, code as i32, message),
        };
        self.send(response)
    }

    fn initialize(&mut self, params: Value) -> Result<Value, Failure> {
        let params: InitializeParams = self::params(params)?;
        let offered = params.capabilities.general.and_then(|g| g.position_encodings).unwrap_or_default();
        // Bytes are what the program's spans count; UTF-16 (the default) otherwise.
        let (encoding, kind) = if offered.contains(&PositionEncodingKind::UTF8) {
            (Encoding::Utf8, PositionEncodingKind::UTF8)
        } else {
            (Encoding::Utf16, PositionEncodingKind::UTF16)
        };
        self.encoding = encoding;
        self.phase = Phase::Running;
        let capabilities = ServerCapabilities {
            position_encoding: Some(kind),
            text_document_sync: Some(TextDocumentSyncCapability::Options(TextDocumentSyncOptions {
                open_close: Some(true),
                change: Some(TextDocumentSyncKind::FULL),
                save: Some(TextDocumentSyncSaveOptions::SaveOptions(SaveOptions { include_text: Some(false) })),
                ..TextDocumentSyncOptions::default()
            })),
            hover_provider: Some(HoverProviderCapability::Simple(true)),
            definition_provider: Some(OneOf::Left(true)),
            references_provider: Some(OneOf::Left(true)),
            completion_provider: Some(CompletionOptions {
                trigger_characters: Some(vec!["(".into(), "{".into()]),
                ..CompletionOptions::default()
            }),
            document_formatting_provider: Some(OneOf::Left(true)),
            document_symbol_provider: Some(OneOf::Left(true)),
            ..ServerCapabilities::default()
        };
        json(InitializeResult {
            capabilities,
            server_info: Some(ServerInfo { name: "gridlore".into(), version: Some(env!("CARGO_PKG_VERSION").into()) }),
        })
    }

    /// The open document and the byte offset of a position in it.
    fn at(&self, p: &TextDocumentPositionParams) -> Result<(&super::documents::Document, usize), Failure> {
        let doc = self.document(&p.text_document.uri)?;
        let offset = LineIndex::new(&doc.text, self.encoding).offset(p.position);
        Ok((doc, offset))
    }

    fn document(&self, uri: &Uri) -> Result<&super::documents::Document, Failure> {
        self.documents
            .get(uri)
            .ok_or_else(|| (ErrorCode::InvalidParams, format!("`{}` is not an open document", uri.as_str())))
    }

    fn answer(&mut self, method: &str, params: Value) -> Result<Value, Failure> {
        let encoding = self.encoding;
        match method {
            req::HoverRequest::METHOD => {
                let p: lsp_types::HoverParams = self::params(params)?;
                let (doc, offset) = self.at(&p.text_document_position_params)?;
                let lines = LineIndex::new(&doc.text, encoding);
                json(hover::hover(&doc.analysis, offset).map(|(value, span)| Hover {
                    contents: HoverContents::Markup(MarkupContent { kind: MarkupKind::Markdown, value }),
                    range: Some(lines.range(span.start, span.end)),
                }))
            }
            req::GotoDefinition::METHOD => {
                let p: lsp_types::GotoDefinitionParams = self::params(params)?;
                let uri = p.text_document_position_params.text_document.uri.clone();
                let (doc, offset) = self.at(&p.text_document_position_params)?;
                json(navigate::definition(&doc.analysis, &uri, encoding, offset).map(GotoDefinitionResponse::Scalar))
            }
            req::References::METHOD => {
                let p: lsp_types::ReferenceParams = self::params(params)?;
                let uri = p.text_document_position.text_document.uri.clone();
                let (doc, offset) = self.at(&p.text_document_position)?;
                let declaration = p.context.include_declaration;
                json(navigate::references(&doc.analysis, &uri, encoding, offset, declaration))
            }
            req::Completion::METHOD => {
                let p: lsp_types::CompletionParams = self::params(params)?;
                let (doc, offset) = self.at(&p.text_document_position)?;
                json(CompletionResponse::Array(complete::complete(&doc.analysis, offset)))
            }
            req::DocumentSymbolRequest::METHOD => {
                let p: lsp_types::DocumentSymbolParams = self::params(params)?;
                let doc = self.document(&p.text_document.uri)?;
                json(DocumentSymbolResponse::Nested(navigate::symbols(&doc.analysis, encoding)))
            }
            req::Formatting::METHOD => {
                let p: lsp_types::DocumentFormattingParams = self::params(params)?;
                let doc = self.document(&p.text_document.uri)?;
                match crate::fmt::format_source(&doc.text) {
                    Ok(formatted) if formatted == doc.text => json(Vec::<TextEdit>::new()),
                    Ok(formatted) => {
                        let lines = LineIndex::new(&doc.text, encoding);
                        json(vec![TextEdit { range: lines.range(0, doc.text.len()), new_text: formatted }])
                    }
                    // A text that does not parse is left as it is; its diagnostics say why.
                    Err(e) => {
                        let message = format!("not formatted: {e}");
                        self.log(MessageType::INFO, message).map_err(|e| (ErrorCode::InternalError, e.to_string()))?;
                        Ok(Value::Null)
                    }
                }
            }
            _ => Err((ErrorCode::MethodNotFound, format!("`{method}` is not a method of this server"))),
        }
    }

    fn notification(&mut self, n: Notification) -> io::Result<()> {
        // Before `initialize` and after `shutdown`, notifications are dropped (but `exit`, handled by the loop).
        if self.phase != Phase::Running {
            return Ok(());
        }
        let method = n.method.clone();
        match catch_unwind(AssertUnwindSafe(|| self.notified(n))) {
            Ok(Ok(Ok(()))) => Ok(()),
            Ok(Ok(Err((_, message)))) => self.log(MessageType::ERROR, format!("`{method}`: {message}")),
            Ok(Err(e)) => Err(e),
            Err(_) => self.log(MessageType::ERROR, format!("internal error while handling `{method}`")),
        }
    }

    fn notified(&mut self, n: Notification) -> io::Result<Result<(), Failure>> {
        let encoding = self.encoding;
        match n.method.as_str() {
            note::DidOpenTextDocument::METHOD => {
                let p: lsp_types::DidOpenTextDocumentParams = match params(n.params) {
                    Ok(p) => p,
                    Err(e) => return Ok(Err(e)),
                };
                let uri = p.text_document.uri;
                self.documents.open(uri.clone(), p.text_document.text, p.text_document.version);
                self.publish(&uri)?;
            }
            note::DidChangeTextDocument::METHOD => {
                let p: lsp_types::DidChangeTextDocumentParams = match params(n.params) {
                    Ok(p) => p,
                    Err(e) => return Ok(Err(e)),
                };
                let uri = p.text_document.uri;
                if self.documents.change(&uri, p.text_document.version, p.content_changes, encoding).is_none() {
                    return Ok(Err((ErrorCode::InvalidParams, format!("`{}` is not open", uri.as_str()))));
                }
                self.publish(&uri)?;
            }
            note::DidSaveTextDocument::METHOD => {
                // A saved file may be included by other open documents: check them all again.
                self.documents.reanalyse_all();
                let uris: Vec<Uri> = self.documents.iter().map(|(uri, _)| uri.clone()).collect();
                for uri in uris {
                    self.publish(&uri)?;
                }
            }
            note::DidCloseTextDocument::METHOD => {
                let p: lsp_types::DidCloseTextDocumentParams = match params(n.params) {
                    Ok(p) => p,
                    Err(e) => return Ok(Err(e)),
                };
                if self.documents.close(&p.text_document.uri) {
                    let cleared = PublishDiagnosticsParams::new(p.text_document.uri, Vec::new(), None);
                    self.notify(note::PublishDiagnostics::METHOD, cleared)?;
                }
            }
            // `initialized`, `$/cancelRequest`, `$/setTrace`, settings: nothing to do.
            _ => {}
        }
        Ok(Ok(()))
    }

    /// Sends the diagnostics of an open document (an empty list once it is clean).
    fn publish(&mut self, uri: &Uri) -> io::Result<()> {
        let Some(doc) = self.documents.get(uri) else {
            return Ok(());
        };
        let list = diagnostics::diagnostics(&doc.analysis, uri, self.encoding);
        let params = PublishDiagnosticsParams::new(uri.clone(), list, Some(doc.version));
        self.notify(note::PublishDiagnostics::METHOD, params)
    }
}
