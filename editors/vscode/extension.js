// The pmo extension's client: starts `pmo lsp` (the language server, over stdio) for .pmo files.
// Plain JavaScript (CommonJS), no build step. Settings: pmo.server.path, pmo.server.extraArgs,
// pmo.trace.server. Highlighting comes from the TextMate grammar even without the server.
"use strict";

const vscode = require("vscode");
const { LanguageClient, TransportKind } = require("vscode-languageclient/node");

/** @type {LanguageClient | undefined} */
let client;
/** @type {vscode.OutputChannel | undefined} */
let output;

function serverOptions() {
  const config = vscode.workspace.getConfiguration("pmo");
  const command = config.get("server.path") || "pmo";
  const extraArgs = config.get("server.extraArgs") || [];
  const run = { command, args: ["lsp", ...extraArgs], transport: TransportKind.stdio };
  return { run, debug: run };
}

async function start() {
  const options = serverOptions();
  client = new LanguageClient("pmo", "pmo language server", options, {
    documentSelector: [
      { scheme: "file", language: "pmo" },
      { scheme: "untitled", language: "pmo" },
    ],
    outputChannel: output,
    synchronize: {
      configurationSection: "pmo",
    },
  });
  try {
    await client.start();
  } catch (err) {
    const command = options.run.command;
    const message =
      `pmo: could not start the language server \`${command} lsp\` (${err && err.message ? err.message : err}). ` +
      "Install pmo (cargo install --path runtime) or set pmo.server.path to the pmo binary.";
    vscode.window.showErrorMessage(message, "Open Settings").then((choice) => {
      if (choice === "Open Settings") {
        vscode.commands.executeCommand("workbench.action.openSettings", "pmo.server");
      }
    });
    client = undefined;
  }
}

async function stop() {
  if (!client) {
    return;
  }
  const c = client;
  client = undefined;
  try {
    await c.stop();
  } catch (_) {
    // a server that already died cannot be stopped; nothing to do
  }
}

/** @param {vscode.ExtensionContext} context */
async function activate(context) {
  output = vscode.window.createOutputChannel("pmo language server");
  context.subscriptions.push(output);
  context.subscriptions.push(
    vscode.commands.registerCommand("pmo.restartServer", async () => {
      await stop();
      await start();
    }),
    vscode.workspace.onDidChangeConfiguration(async (e) => {
      if (e.affectsConfiguration("pmo.server")) {
        await stop();
        await start();
      }
    })
  );
  await start();
}

function deactivate() {
  return stop();
}

module.exports = { activate, deactivate };
