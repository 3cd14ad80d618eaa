// The client's logic without VS Code: `node --test tests/` (part of `npm test`).
// `vscode` is replaced by a stub that records what the extension asks of it. The real
// vscode-languageclient is loaded once (its module graph must resolve under the stub); for
// activate() a recording LanguageClient stands in, so no `pmo` binary is needed.
"use strict";

const test = require("node:test");
const assert = require("node:assert/strict");
const fs = require("node:fs");
const path = require("node:path");
const Module = require("node:module");

const root = path.join(__dirname, "..");
const pkg = JSON.parse(fs.readFileSync(path.join(root, "package.json"), "utf8"));

/** Any property is another stub, callable and constructible (enough for a module to load). */
function deepStub(name) {
  const f = function () {};
  return new Proxy(f, {
    get(t, p) {
      if (p === "prototype") return t.prototype;
      if (p === "then") return undefined;
      if (p === Symbol.toPrimitive) return () => name;
      if (!(p in t)) t[p] = deepStub(`${name}.${String(p)}`);
      return t[p];
    },
    construct: () => deepStub(`${name}()`),
    apply: () => deepStub(`${name}()`),
  });
}

/** A vscode stub with settings `config` that records commands, messages and subscriptions. */
function fakeVscode(config) {
  const calls = { commands: {}, errors: [], executed: [], configListeners: [] };
  const vscode = {
    workspace: {
      getConfiguration: (section) => {
        assert.equal(section, "pmo");
        return { get: (key) => config[key] };
      },
      onDidChangeConfiguration: (fn) => {
        calls.configListeners.push(fn);
        return { dispose() {} };
      },
    },
    window: {
      createOutputChannel: (name) => ({ name, dispose() {}, appendLine() {} }),
      showErrorMessage: (message, ...items) => {
        calls.errors.push({ message, items });
        return Promise.resolve(undefined);
      },
    },
    commands: {
      registerCommand: (id, fn) => {
        calls.commands[id] = fn;
        return { dispose() {} };
      },
      executeCommand: (...args) => {
        calls.executed.push(args);
        return Promise.resolve();
      },
    },
  };
  return { vscode, calls };
}

/** Loads extension.js afresh with `vscode` and `vscode-languageclient/node` replaced. */
function loadExtension(vscode, languageclient) {
  const file = require.resolve(path.join(root, "extension.js"));
  delete require.cache[file];
  const original = Module._load;
  Module._load = function (request, ...rest) {
    if (request === "vscode") return vscode;
    if (request === "vscode-languageclient/node" && languageclient) return languageclient;
    return original.call(this, request, ...rest);
  };
  try {
    return require(file);
  } finally {
    Module._load = original;
  }
}

/** A LanguageClient that records its construction and whose start() resolves or rejects. */
function recordingClient(startError) {
  const made = [];
  class LanguageClient {
    constructor(id, name, serverOptions, clientOptions) {
      this.args = { id, name, serverOptions, clientOptions };
      this.stopped = false;
      made.push(this);
    }
    start() {
      return startError ? Promise.reject(startError) : Promise.resolve();
    }
    stop() {
      this.stopped = true;
      return Promise.resolve();
    }
  }
  return { made, module: { LanguageClient, TransportKind: { stdio: 0, ipc: 1, pipe: 2, socket: 3 } } };
}

function context() {
  return { subscriptions: [] };
}

test("package.json: language, grammar, snippets, settings, entry point", () => {
  assert.equal(pkg.main, "./extension.js");
  assert.ok(fs.existsSync(path.join(root, pkg.main)));
  assert.deepEqual(pkg.activationEvents, ["onLanguage:pmo"]);
  const lang = pkg.contributes.languages[0];
  assert.equal(lang.id, "pmo");
  assert.deepEqual(lang.extensions, [".pmo"]);
  assert.equal(pkg.contributes.grammars[0].scopeName, "source.pmo");
  for (const rel of [lang.configuration, pkg.contributes.grammars[0].path, pkg.contributes.snippets[0].path]) {
    JSON.parse(fs.readFileSync(path.join(root, rel), "utf8"));
  }
  const props = pkg.contributes.configuration.properties;
  assert.equal(props["pmo.server.path"].default, "pmo");
  assert.deepEqual(props["pmo.server.extraArgs"].default, []);
  assert.equal(props["pmo.trace.server"].default, "off");
  assert.ok(pkg.contributes.commands.some((c) => c.command === "pmo.restartServer"));
  // pmo lsp's own semantic token types (runtime/src/lsp/semantic.rs): motion and unit
  const types = Object.fromEntries(pkg.contributes.semanticTokenTypes.map((t) => [t.id, t.superType]));
  assert.deepEqual(types, { motion: "keyword", unit: "type" });
  const scopes = pkg.contributes.semanticTokenScopes[0];
  assert.equal(scopes.language, "pmo");
  assert.deepEqual(Object.keys(scopes.scopes).sort(), ["motion", "unit"]);
  // vscode-languageclient's own engine must be satisfied by ours (same or newer minimum)
  const lc = JSON.parse(fs.readFileSync(path.join(root, "node_modules/vscode-languageclient/package.json"), "utf8"));
  const min = (range) => range.replace(/^[\^~>=]+/, "").split(".").map(Number);
  const [ours, theirs] = [min(pkg.engines.vscode), min(lc.engines.vscode)];
  assert.ok(
    ours[0] > theirs[0] || (ours[0] === theirs[0] && ours[1] >= theirs[1]),
    `engines.vscode ${pkg.engines.vscode} is older than vscode-languageclient's ${lc.engines.vscode}`
  );
});

test("snippets: every one has a prefix, a body and a description", () => {
  const snippets = JSON.parse(fs.readFileSync(path.join(root, "snippets/pmo.json"), "utf8"));
  const prefixes = new Set();
  for (const [name, s] of Object.entries(snippets)) {
    assert.ok(typeof s.prefix === "string" && s.prefix.length > 0, `${name}: prefix`);
    assert.ok(Array.isArray(s.body) && s.body.length > 0, `${name}: body`);
    assert.ok(typeof s.description === "string", `${name}: description`);
    assert.ok(!prefixes.has(s.prefix), `${name}: prefix ${s.prefix} used twice`);
    prefixes.add(s.prefix);
  }
  for (const p of ["robot", "card", "path", "move", "goto", "wait", "home", "fn"]) {
    assert.ok(prefixes.has(p), `a snippet with prefix ${p}`);
  }
});

test("the real vscode-languageclient/node loads and has what extension.js uses", () => {
  const original = Module._load;
  const stub = deepStub("vscode");
  Module._load = function (request, ...rest) {
    if (request === "vscode") return stub;
    return original.call(this, request, ...rest);
  };
  try {
    const lc = require(require.resolve("vscode-languageclient/node", { paths: [root] }));
    assert.equal(typeof lc.LanguageClient, "function");
    assert.equal(lc.TransportKind.stdio, 0);
  } finally {
    Module._load = original;
  }
});

test("activate starts `pmo lsp` over stdio with the configured path and arguments", async () => {
  const { vscode, calls } = fakeVscode({ "server.path": "/opt/pmo/bin/pmo", "server.extraArgs": ["--log", "x"] });
  const lc = recordingClient();
  const ext = loadExtension(vscode, lc.module);
  const ctx = context();
  await ext.activate(ctx);
  assert.equal(lc.made.length, 1);
  const { id, serverOptions, clientOptions } = lc.made[0].args;
  assert.equal(id, "pmo");
  assert.deepEqual(serverOptions.run, { command: "/opt/pmo/bin/pmo", args: ["lsp", "--log", "x"], transport: 0 });
  assert.deepEqual(serverOptions.debug, serverOptions.run);
  assert.ok(clientOptions.documentSelector.every((d) => d.language === "pmo"));
  assert.ok(clientOptions.documentSelector.some((d) => d.scheme === "file"));
  assert.ok(ctx.subscriptions.length >= 3);
  assert.equal(calls.errors.length, 0);

  // the restart command stops the client and starts a new one
  await calls.commands["pmo.restartServer"]();
  assert.equal(lc.made.length, 2);
  assert.ok(lc.made[0].stopped);

  // a change of pmo.server.* restarts it; another setting does not
  await calls.configListeners[0]({ affectsConfiguration: (s) => s === "pmo.server" });
  assert.equal(lc.made.length, 3);
  await calls.configListeners[0]({ affectsConfiguration: () => false });
  assert.equal(lc.made.length, 3);

  await ext.deactivate();
  assert.ok(lc.made[2].stopped);
});

test("defaults: the command is `pmo lsp`", async () => {
  const { vscode } = fakeVscode({});
  const lc = recordingClient();
  const ext = loadExtension(vscode, lc.module);
  await ext.activate(context());
  assert.deepEqual(lc.made[0].args.serverOptions.run.command, "pmo");
  assert.deepEqual(lc.made[0].args.serverOptions.run.args, ["lsp"]);
  await ext.deactivate();
});

test("a server that cannot start gives one error naming the setting, and activation still succeeds", async () => {
  const { vscode, calls } = fakeVscode({ "server.path": "no-such-pmo" });
  const lc = recordingClient(new Error("spawn no-such-pmo ENOENT"));
  const ext = loadExtension(vscode, lc.module);
  await ext.activate(context());
  assert.equal(calls.errors.length, 1);
  assert.match(calls.errors[0].message, /no-such-pmo lsp/);
  assert.match(calls.errors[0].message, /pmo\.server\.path/);
  assert.ok(calls.commands["pmo.restartServer"], "the restart command is there to try again");
  await ext.deactivate(); // nothing to stop: no throw
});
