// Checks the VS Code extension in editors/vscode without VS Code: its package.json
// contributions point at files that exist and agree with each other, and extension.js,
// loaded with a recording fake of the `vscode` API and of vscode-languageclient's
// LanguageClient, starts `gridlore lsp` (or the `gridlore.path` program) for
// gridlore-rules documents, restarts it when the setting changes, and reports a server
// that cannot start.
//
//   node editors/test/extension.mjs

import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';

const require = createRequire(import.meta.url);
const Module = require('node:module');
const vscodeDir = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', 'vscode');
const readJson = (file) => JSON.parse(fs.readFileSync(path.join(vscodeDir, file), 'utf8'));

const failures = [];
let checks = 0;
function check(ok, message) {
  checks += 1;
  if (!ok) failures.push(message);
}
const same = (a, b) => JSON.stringify(a) === JSON.stringify(b);

// ─────────────────────────────── the manifest ─────────────────────────────

const manifest = readJson('package.json');
const [language] = manifest.contributes.languages;
const [grammarEntry] = manifest.contributes.grammars;
check(language.id === 'gridlore-rules', `language id ${language.id}`);
check(same(language.extensions, ['.rules']), `language extensions ${JSON.stringify(language.extensions)}`);
check(grammarEntry.language === language.id, `the grammar is for ${grammarEntry.language}`);
check(manifest.activationEvents.includes(`onLanguage:${language.id}`), 'no activation on the language');
const grammar = readJson(grammarEntry.path);
check(grammar.scopeName === grammarEntry.scopeName, `scopeName ${grammar.scopeName} in the grammar, ${grammarEntry.scopeName} in package.json`);
const configuration = readJson(language.configuration);
check(configuration.comments.lineComment === '#', 'the line comment is not #');
check(
  configuration.autoClosingPairs.some((p) => p.open === '"') && configuration.brackets.some((b) => same(b, ['{', '}'])),
  'brackets or auto-closing pairs are missing',
);
new RegExp(configuration.wordPattern);
new RegExp(configuration.folding.markers.start);
new RegExp(configuration.indentationRules.increaseIndentPattern);
const setting = manifest.contributes.configuration.properties['gridlore.path'];
check(setting && setting.default === 'gridlore' && setting.type === 'string', 'gridlore.path is not a string setting with default gridlore');
check(fs.existsSync(path.join(vscodeDir, manifest.main)), `main ${manifest.main} does not exist`);
check(fs.existsSync(path.join(vscodeDir, '.vscodeignore')), 'no .vscodeignore');
check(Boolean(manifest.dependencies['vscode-languageclient']), 'vscode-languageclient is not a dependency');
const lock = readJson('package-lock.json');
check(Boolean(lock.packages['node_modules/vscode-languageclient']), 'package-lock.json does not lock vscode-languageclient');

// ───────────────────────────── the fakes ──────────────────────────────────

const settings = new Map();
const configListeners = [];
const commands = new Map();
const errors = [];
const watchers = [];
const clients = [];
let startError;

const vscode = {
  workspace: {
    getConfiguration: (section) => ({ get: (key) => settings.get(`${section}.${key}`) }),
    onDidChangeConfiguration: (listener) => {
      configListeners.push(listener);
      return { dispose() {} };
    },
    createFileSystemWatcher: (glob) => {
      const watcher = { glob, dispose() {} };
      watchers.push(watcher);
      return watcher;
    },
  },
  window: {
    showErrorMessage: (message) => {
      errors.push(message);
      return Promise.resolve(undefined);
    },
  },
  commands: {
    registerCommand: (id, handler) => {
      commands.set(id, handler);
      return { dispose() {} };
    },
  },
};

class LanguageClient {
  constructor(id, name, serverOptions, clientOptions) {
    Object.assign(this, { id, name, serverOptions, clientOptions, running: false, stops: 0 });
    clients.push(this);
  }
  async start() {
    if (startError) throw startError;
    this.running = true;
  }
  isRunning() {
    return this.running;
  }
  async stop() {
    this.stops += 1;
    this.running = false;
  }
}

const load = Module._load;
Module._load = function (request, parent, isMain) {
  if (request === 'vscode') return vscode;
  if (request === 'vscode-languageclient/node') return { LanguageClient };
  return load.call(this, request, parent, isMain);
};
const extension = require(path.join(vscodeDir, manifest.main));
Module._load = load;

const changeSetting = async (key, value) => {
  settings.set(key, value);
  const event = { affectsConfiguration: (section) => key === section || key.startsWith(`${section}.`) };
  for (const listener of configListeners) listener(event);
  // The listener starts a restart without returning it; the fakes settle at once.
  await new Promise((resolve) => setTimeout(resolve, 20));
};

// ─────────────────────────────── the client ───────────────────────────────

const context = { subscriptions: [] };
await extension.activate(context);
check(clients.length === 1, `activate made ${clients.length} clients`);
let [first] = clients;
check(first.id === 'gridlore', `client id ${first.id} (the trace setting gridlore.trace.server needs "gridlore")`);
check(same(first.serverOptions, { command: 'gridlore', args: ['lsp'] }), `server ${JSON.stringify(first.serverOptions)}`);
check(
  first.clientOptions.documentSelector.length > 0 && first.clientOptions.documentSelector.every((d) => d.language === language.id),
  `document selector ${JSON.stringify(first.clientOptions.documentSelector)}`,
);
check(watchers.length === 1 && watchers[0].glob === '**/*.rules', `file watchers ${JSON.stringify(watchers.map((w) => w.glob))}`);
check(first.clientOptions.synchronize.fileEvents === watchers[0], 'the client is not told of .rules files changing');
check(context.subscriptions.includes(watchers[0]), 'the watcher is not disposed with the extension');
check(first.running, 'the client was not started');
for (const { command } of manifest.contributes.commands) {
  check(commands.has(command), `command ${command} is declared in package.json but not registered`);
}

// Another setting changes: nothing restarts.
await changeSetting('editor.tabSize', 2);
check(clients.length === 1 && first.stops === 0, 'a change of another setting restarted the server');

// gridlore.path changes: the old server stops, a new one starts with the new program.
await changeSetting('gridlore.path', '  /opt/gridlore/bin/gridlore ');
check(first.stops === 1, 'the old server was not stopped');
check(clients.length === 2, `${clients.length} clients after the change`);
check(same(clients[1].serverOptions, { command: '/opt/gridlore/bin/gridlore', args: ['lsp'] }), `server ${JSON.stringify(clients[1].serverOptions)}`);

// An empty setting means the default.
await changeSetting('gridlore.path', '');
check(same(clients[2].serverOptions.command, 'gridlore'), `an empty gridlore.path started ${clients[2].serverOptions.command}`);

// A program that cannot start: one error message that names it and the setting.
startError = new Error('spawn /nowhere/gridlore ENOENT');
await changeSetting('gridlore.path', '/nowhere/gridlore');
check(errors.length === 1 && errors[0].includes('/nowhere/gridlore lsp') && errors[0].includes('gridlore.path'), `errors ${JSON.stringify(errors)}`);

// The restart command tries again; deactivate stops the server that runs.
startError = undefined;
settings.set('gridlore.path', 'gridlore');
await commands.get('gridlore.restartServer')();
const last = clients[clients.length - 1];
check(last.running && same(last.serverOptions.command, 'gridlore'), 'the restart command did not start the server');
await extension.deactivate();
check(!last.running && last.stops === 1, 'deactivate did not stop the server');
check(clients.filter((c) => c.running).length === 0, 'a server still runs after deactivate');

for (const f of failures) console.error(`FAIL ${f}`);
console.log(`extension: ${checks - failures.length} passed, ${failures.length} failed`);
process.exit(failures.length === 0 ? 0 : 1);
