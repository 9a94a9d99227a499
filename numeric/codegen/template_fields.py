"""The template fields of the C step's optional parts: the arithmetic type, the recurrent
mode's memory sensitivity (``dmem_dA``) and a controller's own states (``aux``)."""

from __future__ import annotations

from srwnn.numeric.codegen.precision import C_TYPE


def precision_fields(precision: str, recurrent: bool) -> dict[str, object]:
    """Template fields of the arithmetic type and of the recurrent mode's extra buffers."""
    fields: dict[str, object] = {"PRECISION": precision, "REAL": C_TYPE[precision],
                                 "SINGLE": int(precision == "single")}
    keys = ("SENS_IN", "SENS_OUT", "SENS_ARG", "SENS_RES", "SENS_NULL", "SENS_CHECK",
            "SENS_OUT_CHECK", "SENS_COPY", "SENS_FINITE", "SENS_OUT_FINITE", "SENS_DOC",
            "SENS_DOC_NEXT")
    if not recurrent:
        return {**fields, **dict.fromkeys(keys, "")}
    fields.update({
        "SENS_IN": "\n    const srwnn_real dmem_dA[SRWNN_N_SENS],",
        "SENS_OUT": ",\n    srwnn_real dmem_dA_next[SRWNN_N_SENS]",
        "SENS_ARG": "\n    arg[5] = dmem_dA;",
        "SENS_RES": "\n    res[4] = dmem_dA_next;",
        "SENS_NULL": " || !dmem_dA || !dmem_dA_next",
        "SENS_CHECK": "\n      || !srwnn_within(dmem_dA, SRWNN_N_SENS, SRWNN_INPUT_MAX)",
        "SENS_OUT_CHECK": "\n        || !srwnn_within(dmem_dA_next, SRWNN_N_SENS, "
                          "SRWNN_INPUT_MAX)",
        "SENS_FINITE": "\n              && srwnn_all_finite(dmem_dA, SRWNN_N_SENS)",
        "SENS_OUT_FINITE": "\n                && srwnn_all_finite(dmem_dA_next, SRWNN_N_SENS)",
        "SENS_COPY": "\n    srwnn_copy(dmem_dA_next, dmem_dA, SRWNN_N_SENS);",
        "SENS_DOC": ", dmem_dA",
        "SENS_DOC_NEXT": ", dmem_dA_next",
    })
    return fields


def aux_fields(n_aux: int, arg: int, res: int) -> dict[str, object]:
    """Template fields of a controller with states of its own (``aux``, ``aux_next``)."""
    keys = ("AUX_IN", "AUX_OUT", "AUX_ARG", "AUX_RES", "AUX_NULL", "AUX_CHECK",
            "AUX_OUT_CHECK", "AUX_FINITE", "AUX_OUT_FINITE", "AUX_COPY", "AUX_DOC",
            "AUX_DOC_NEXT")
    if not n_aux:
        return dict.fromkeys(keys, "")
    return {
        "AUX_IN": "\n    const srwnn_real aux[SRWNN_N_AUX],",
        "AUX_OUT": ",\n    srwnn_real aux_next[SRWNN_N_AUX]",
        "AUX_ARG": f"\n    arg[{arg}] = aux;",
        "AUX_RES": f"\n    res[{res}] = aux_next;",
        "AUX_NULL": " || !aux || !aux_next",
        "AUX_CHECK": "\n      || !srwnn_within(aux, SRWNN_N_AUX, SRWNN_INPUT_MAX)",
        "AUX_OUT_CHECK": "\n        || !srwnn_within(aux_next, SRWNN_N_AUX, SRWNN_INPUT_MAX)",
        "AUX_FINITE": "\n              && srwnn_all_finite(aux, SRWNN_N_AUX)",
        "AUX_OUT_FINITE": "\n                && srwnn_all_finite(aux_next, SRWNN_N_AUX)",
        "AUX_COPY": "\n    srwnn_copy(aux_next, aux, SRWNN_N_AUX);",
        "AUX_DOC": ", aux",
        "AUX_DOC_NEXT": ", aux_next",
    }


__all__ = ["aux_fields", "precision_fields"]
