// First script of report.html: records every problem the page meets (script
// errors, console.error, failed or blocked resources) so that report.js can
// write them into the page (#rvd-selfcheck) for people and the browser test.
(function () {
  "use strict";
  var problems = [];
  window.__rvdProblems = problems;
  function note(kind, text) { problems.push(kind + ": " + String(text).slice(0, 500)); }
  window.addEventListener("error", function (e) {
    var t = e.target;
    if (t && t !== window && (t.src || t.href)) note("resource", t.src || t.href);
    else note("error", (e.message || "script error") + " at " + (e.filename || "") + ":" + (e.lineno || 0));
  }, true);
  window.addEventListener("unhandledrejection", function (e) { note("rejection", e.reason); });
  document.addEventListener("securitypolicyviolation", function (e) {
    note("blocked", e.blockedURI + " (" + e.violatedDirective + ")");
  });
  var orig = console.error;
  console.error = function () {
    note("console.error", Array.prototype.map.call(arguments, String).join(" "));
    return orig.apply(console, arguments);
  };
})();
