'use strict';
// The VS Code client for gridlore's rule language. Highlighting and the language
// configuration are declared in package.json and need no code; this file starts the
// language server, `gridlore lsp` over stdio, for `.rules` documents, and restarts it
// when the `gridlore.path` setting changes or on the command "gridlore: Restart the
// language server".

const vscode = require('vscode');
const { LanguageClient } = require('vscode-languageclient/node');

const LANGUAGE = 'gridlore-rules';

/** The running client, or undefined when none runs (not started, or its start failed). */
let client;
/** Starts and stops one after another, so that a quick second restart waits for the first. */
let queue = Promise.resolve();

/** The command that starts the server: `gridlore.path` (default `gridlore`) with `lsp`. */
function serverOptions() {
  const configured = vscode.workspace.getConfiguration('gridlore').get('path');
  const command = typeof configured === 'string' && configured.trim() !== '' ? configured.trim() : 'gridlore';
  // No `transport` field: with TransportKind.stdio the client would append `--stdio` to
  // the arguments, and `gridlore lsp` speaks over stdio without being told.
  return { command, args: ['lsp'] };
}

async function start(watcher) {
  const server = serverOptions();
  const next = new LanguageClient('gridlore', 'gridlore', server, {
    documentSelector: [
      { scheme: 'file', language: LANGUAGE },
      { scheme: 'untitled', language: LANGUAGE },
    ],
    // An included file changed on disk: the server re-checks the files that include it.
    synchronize: { fileEvents: watcher },
  });
  try {
    await next.start();
    client = next;
  } catch (err) {
    const reason = err && err.message ? err.message : String(err);
    vscode.window.showErrorMessage(
      `gridlore: could not start \`${server.command} lsp\` (${reason}). Set "gridlore.path" to a gridlore ` +
        'program that has the `lsp` command; highlighting works without it.',
    );
  }
}

async function stop() {
  const old = client;
  client = undefined;
  if (old && old.isRunning()) {
    try {
      await old.stop();
    } catch (err) {
      // A server that does not answer the shutdown request in time is left behind by the
      // client; nothing more can be done from here.
    }
  }
}

function restart(watcher) {
  queue = queue.then(stop).then(() => start(watcher));
  return queue;
}

/** Called by VS Code when the first `.rules` document opens. */
function activate(context) {
  const watcher = vscode.workspace.createFileSystemWatcher('**/*.rules');
  context.subscriptions.push(
    watcher,
    vscode.commands.registerCommand('gridlore.restartServer', () => restart(watcher)),
    vscode.workspace.onDidChangeConfiguration((event) => {
      if (event.affectsConfiguration('gridlore.path')) {
        restart(watcher);
      }
    }),
  );
  return restart(watcher);
}

function deactivate() {
  queue = queue.then(stop);
  return queue;
}

module.exports = { activate, deactivate };
